# An outside Makefile project: lepp only through pkg-config from an installed
# prefix (PKG_CONFIG_PATH=PREFIX/lib/pkgconfig).
#   app-shared: $(pkg-config --cflags --libs lepp)              liblepp.so
#   app-static: pkg-config --static: -llepp taken as liblepp.a (-Bstatic),
#               the system libraries of Libs.private as usual
#   app-fortran: the Fortran module source named by the .pc file
CFLAGS ?= -O2 -std=c11 -Wall -Wextra -Wpedantic -Werror
PKG_CONFIG ?= pkg-config
SRC ?= ..
LEPP_CFLAGS := $(shell $(PKG_CONFIG) --cflags lepp)
LEPP_LIBS := $(shell $(PKG_CONFIG) --libs lepp)
LEPP_STATIC := $(shell $(PKG_CONFIG) --static --libs lepp)
LEPP_LIBDIR := $(shell $(PKG_CONFIG) --variable=libdir lepp)
LEPP_F90 := $(shell $(PKG_CONFIG) --variable=fortran_module lepp)

all: app-shared app-static app-fortran

app-shared: $(SRC)/refine.c
	$(CC) $(CFLAGS) $(LEPP_CFLAGS) $< $(LEPP_LIBS) -Wl,-rpath,$(LEPP_LIBDIR) -o $@

app-static: $(SRC)/refine.c
	$(CC) $(CFLAGS) $(LEPP_CFLAGS) $< -Wl,-Bstatic $(filter -L% -llepp,$(LEPP_STATIC)) -Wl,-Bdynamic \
	  $(filter-out -L% -llepp,$(LEPP_STATIC)) -o $@

lepp.o: $(LEPP_F90)
	$(FC) -c $< -o $@

app-fortran: $(SRC)/refine.f90 lepp.o
	$(FC) -std=f2008 -Wall -Werror $< lepp.o $(LEPP_LIBS) -Wl,-rpath,$(LEPP_LIBDIR) -o $@
