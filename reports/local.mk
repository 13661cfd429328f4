# reports: see the issue that builds it
