# reference/: the CVODE two-body reference solver (issue 3).
noinst_LIBRARIES += reference/libsandref.a
reference_libsandref_a_SOURCES = reference/sandref.h reference/curve.h \
	reference/curve.c reference/ode.h reference/ode.c reference/sandref.c \
	reference/collide.c reference/vcrit.c reference/vibrate.c
SANDREF_LIBS = reference/libsandref.a src/libsand.a $(SUNDIALS_LIBS) $(GSL_LIBS) -lm

bin_PROGRAMS += sand-ref
sand_ref_SOURCES = reference/main.c
sand_ref_LDADD = $(SANDREF_LIBS)
