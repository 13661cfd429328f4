noinst_HEADERS += tests/tap.h
