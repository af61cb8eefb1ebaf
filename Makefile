# Builds, installs and packages the C library (liblepp.so, liblepp.a, the
# headers, pkg-config and CMake files) and the command-line program lepp
# (bin/lepp) over cargo:
#
#   make                                   build into $(CARGO_TARGET_DIR)/install/
#   make install PREFIX=/opt/lepp          (also DESTDIR=, BINDIR=, LIBDIR=, INCLUDEDIR=, DATADIR=)
#   make uninstall PREFIX=/opt/lepp        removes exactly what install wrote
#   make dist [DISTDIR=.]                  DISTDIR/lepp-VERSION.tar.gz, crates vendored
#   make check-install                     ffi-tests/install/run.sh
#   make mpi [MPICC=mpicc] [METIS=1]       the MPI layer beside liblepp: $(CARGO_TARGET_DIR)/install/lepp_mpi.o
#
# The MPI layer (include/lepp_mpi.h, mpi/lepp_mpi.c) is installed as a
# header and a source file (share/lepp/lepp_mpi.c), never compiled into
# liblepp: MPI implementations are not ABI-compatible, so the user's own
# mpicc builds it (`make mpi` does that here, for the tests and examples).
#
# Plain make over cargo, not cargo-c: cargo-c is not installed here and would
# itself be a crate to build; what it adds for lepp (the SONAME, the
# pkg-config file) is a few lines here and in capi/build.rs.
#
# The version comes from Cargo.toml ([workspace.package] version), nowhere
# else. GNU make, Linux/ELF (GNU ld, objcopy, ar, readelf).

PREFIX ?= /usr/local
BINDIR ?= $(PREFIX)/bin
LIBDIR ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
DATADIR ?= $(PREFIX)/share
DESTDIR ?=
CARGO ?= cargo
LD ?= ld
OBJCOPY ?= objcopy
AR ?= ar
READELF ?= readelf
MPICC ?= mpicc
INSTALL ?= install
CARGO_TARGET_DIR ?= $(CURDIR)/target
export CARGO_TARGET_DIR

VERSION := $(shell awk '/^\[/ { s = ($$0 == "[workspace.package]") } s && $$1 == "version" { gsub(/"/, "", $$3); print $$3; exit }' Cargo.toml)
ifeq ($(VERSION),)
$(error no [workspace.package] version in Cargo.toml)
endif
MAJOR := $(word 1,$(subst ., ,$(VERSION)))
MINOR := $(word 2,$(subst ., ,$(VERSION)))

# An unpacked `make dist` tarball has the crates in vendor/ (and
# .cargo/config.toml pointing there): build from them, never the network.
ifneq ($(wildcard vendor/.),)
CARGO_FLAGS ?= --offline --frozen
else
CARGO_FLAGS ?= --locked
endif

REL := $(CARGO_TARGET_DIR)/release
B := $(CARGO_TARGET_DIR)/install
DIST := lepp-$(VERSION)
DISTDIR ?= .

.PHONY: all build install uninstall dist check-install clean-install print-version mpi
all: build

print-version:
	@echo $(VERSION)

# `cargo rustc ... --print native-static-libs` builds what `cargo build
# --release -p lepp-capi` does and says which system libraries a static link
# of liblepp.a needs (cargo replays the note when nothing is rebuilt). The
# installed copies are stripped of debug information; liblepp.a is the
# prelinked one of scripts/embed-static.sh (only lepp_* global). The CLI is
# the core package's binary `lepp` (src/bin/lepp/), stripped the same way.
build:
	@mkdir -p $(B)
	$(CARGO) rustc --release -p lepp-capi --lib $(CARGO_FLAGS) -- --print native-static-libs 2> $(B)/cargo.log \
	  || { cat $(B)/cargo.log >&2; exit 1; }
	$(CARGO) build --release -p lepp --bin lepp $(CARGO_FLAGS)
	$(OBJCOPY) --strip-debug $(REL)/lepp $(B)/lepp
	@grep -v '^note: native-static-libs' $(B)/cargo.log | grep -v '^ *$$' >&2 || true
	sed -n 's/^note: native-static-libs: //p' $(B)/cargo.log | tail -n 1 > $(B)/native-static-libs
	@test -s $(B)/native-static-libs || { echo "make: cargo printed no native-static-libs" >&2; exit 1; }
	LD=$(LD) OBJCOPY=$(OBJCOPY) AR=$(AR) READELF=$(READELF) bash scripts/embed-static.sh $(REL)/liblepp.a $(B)/liblepp.a
	$(OBJCOPY) --strip-debug $(B)/liblepp.a
	$(OBJCOPY) --strip-debug $(REL)/liblepp.so $(B)/liblepp.so.$(VERSION)
	$(READELF) -d $(B)/liblepp.so.$(VERSION) | sed -n 's/.*Library soname: \[\(.*\)\]/\1/p' > $(B)/soname
	@test -s $(B)/soname || { echo "make: liblepp.so has no SONAME (capi/build.rs)" >&2; exit 1; }
	@echo "lepp $(VERSION): $(B)/liblepp.so.$(VERSION) (SONAME $$(cat $(B)/soname)), $(B)/liblepp.a, $(B)/lepp; static link: $$(cat $(B)/native-static-libs)"

# Paths inside the .pc file relative to ${prefix} where they are under it.
PC_LIBDIR = $(patsubst $(PREFIX)/%,$${prefix}/%,$(LIBDIR))
PC_INCLUDEDIR = $(patsubst $(PREFIX)/%,$${prefix}/%,$(INCLUDEDIR))
PC_DATADIR = $(patsubst $(PREFIX)/%,$${prefix}/%,$(DATADIR))
CMAKEDIR = $(LIBDIR)/cmake/lepp
INSTALLED = $(BINDIR)/lepp $(INCLUDEDIR)/lepp.h $(INCLUDEDIR)/lepp.hpp $(INCLUDEDIR)/lepp.f90 $(INCLUDEDIR)/lepp_mpi.h \
  $(DATADIR)/lepp/lepp_mpi.c \
  $(LIBDIR)/liblepp.so.$(VERSION) $(LIBDIR)/liblepp.so $(LIBDIR)/liblepp.a \
  $(LIBDIR)/pkgconfig/lepp.pc $(CMAKEDIR)/leppConfig.cmake $(CMAKEDIR)/leppConfigVersion.cmake

install: build
	@case "$(PREFIX)" in /*) ;; *) echo "make install: PREFIX must be an absolute path" >&2; exit 1;; esac
	$(INSTALL) -d $(DESTDIR)$(BINDIR) $(DESTDIR)$(INCLUDEDIR) $(DESTDIR)$(LIBDIR)/pkgconfig $(DESTDIR)$(CMAKEDIR) $(DESTDIR)$(DATADIR)/lepp
	$(INSTALL) -m 755 $(B)/lepp $(DESTDIR)$(BINDIR)/
	$(INSTALL) -m 644 include/lepp.h include/lepp.hpp include/lepp.f90 include/lepp_mpi.h $(DESTDIR)$(INCLUDEDIR)/
	$(INSTALL) -m 644 mpi/lepp_mpi.c $(DESTDIR)$(DATADIR)/lepp/
	$(INSTALL) -m 755 $(B)/liblepp.so.$(VERSION) $(DESTDIR)$(LIBDIR)/
	soname=$$(cat $(B)/soname); \
	  ln -sfn liblepp.so.$(VERSION) $(DESTDIR)$(LIBDIR)/$$soname && \
	  ln -sfn $$soname $(DESTDIR)$(LIBDIR)/liblepp.so
	$(INSTALL) -m 644 $(B)/liblepp.a $(DESTDIR)$(LIBDIR)/
	sed -e 's|@PREFIX@|$(PREFIX)|g' -e 's|@PC_LIBDIR@|$(PC_LIBDIR)|g' \
	    -e 's|@PC_INCLUDEDIR@|$(PC_INCLUDEDIR)|g' -e 's|@PC_DATADIR@|$(PC_DATADIR)|g' -e 's|@VERSION@|$(VERSION)|g' \
	    -e "s|@NATIVE_LIBS@|$$(cat $(B)/native-static-libs)|g" \
	    packaging/lepp.pc.in > $(DESTDIR)$(LIBDIR)/pkgconfig/lepp.pc
	sed -e "s|@LIBDIR_FROM_CMAKEDIR@|$$(realpath -m --relative-to=$(CMAKEDIR) $(LIBDIR))|g" \
	    -e "s|@INCLUDEDIR_FROM_CMAKEDIR@|$$(realpath -m --relative-to=$(CMAKEDIR) $(INCLUDEDIR))|g" \
	    -e 's|@VERSION@|$(VERSION)|g' -e 's|@MAJOR@|$(MAJOR)|g' -e 's|@MINOR@|$(MINOR)|g' \
	    -e "s|@SONAME@|$$(cat $(B)/soname)|g" \
	    -e "s|@CMAKE_NATIVE_LIBS@|$$(sed -e 's/^-l//' -e 's/ -l/;/g' $(B)/native-static-libs)|g" \
	    packaging/leppConfig.cmake.in > $(DESTDIR)$(CMAKEDIR)/leppConfig.cmake
	sed -e 's|@VERSION@|$(VERSION)|g' -e 's|@MAJOR@|$(MAJOR)|g' -e 's|@MINOR@|$(MINOR)|g' \
	    -e "s|@SIZEOF_VOID_P@|$$(($$(getconf LONG_BIT) / 8))|g" \
	    packaging/leppConfigVersion.cmake.in > $(DESTDIR)$(CMAKEDIR)/leppConfigVersion.cmake
	@echo "installed lepp $(VERSION) into $(DESTDIR)$(PREFIX); the command: $(BINDIR)/lepp"

uninstall:
	soname=$$(cat $(B)/soname 2>/dev/null || echo liblepp.so.$(MAJOR)); \
	  rm -f $(addprefix $(DESTDIR),$(INSTALLED)) $(DESTDIR)$(LIBDIR)/$$soname
	-rmdir $(DESTDIR)$(CMAKEDIR) $(DESTDIR)$(DATADIR)/lepp 2>/dev/null
	@echo "removed lepp $(VERSION) from $(DESTDIR)$(PREFIX)"

# The committed tree (git archive: no target/, no fuzz corpus or artifacts,
# nothing untracked) plus every crate of Cargo.lock in vendor/ and a
# .cargo/config.toml that points cargo at it, so that the unpacked tarball
# builds with `cargo build --offline --frozen` and `make install`.
dist:
	@git rev-parse --git-dir >/dev/null 2>&1 || { echo "make dist: needs the git repository" >&2; exit 1; }
	@git diff --quiet HEAD -- || echo "make dist: warning: uncommitted changes are not in the tarball" >&2
	rm -rf $(B)/dist && mkdir -p $(B)/dist
	git archive --format=tar --prefix=$(DIST)/ HEAD | tar -x -C $(B)/dist
	mkdir -p $(B)/dist/$(DIST)/.cargo
	cd $(B)/dist/$(DIST) && $(CARGO) vendor --locked --versioned-dirs vendor > .cargo/config.toml
	mkdir -p $(DISTDIR)
	tar -C $(B)/dist -czf $(DISTDIR)/$(DIST).tar.gz $(DIST)
	rm -rf $(B)/dist
	@echo "wrote $(DISTDIR)/$(DIST).tar.gz ($$(du -h $(DISTDIR)/$(DIST).tar.gz | cut -f1))"

check-install:
	bash ffi-tests/install/run.sh

# The MPI layer compiled by your MPI's compiler wrapper, next to the
# libraries of `make build`; link it before liblepp:
#   mpicc app.c target/install/lepp_mpi.o target/install/liblepp.a -lpthread -ldl -lm
# METIS=1: lepp_mpi_partition by METIS (Debian libmetis-dev; link -lmetis too).
MPI_CFLAGS = -O2 -std=c11 -Wall -Wextra -Iinclude $(if $(METIS),-DLEPP_WITH_METIS)
mpi: build
	$(MPICC) $(MPI_CFLAGS) -c mpi/lepp_mpi.c -o $(B)/lepp_mpi.o
	@echo "lepp MPI layer: $(B)/lepp_mpi.o ($(if $(METIS),METIS,coordinate bisection) partitioner; built by $(MPICC))"

clean-install:
	rm -rf $(B)
