# bench: see the issue that builds it
