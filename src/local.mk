lib_LIBRARIES += src/libsand.a
include_HEADERS += src/sand.h
src_libsand_a_SOURCES = \
	src/error.c \
	src/material.c \
	src/jkr.c \
	src/plastic.c
