# reference: see the issue that builds it
