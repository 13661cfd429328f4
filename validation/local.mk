# validation: see the issue that builds it
