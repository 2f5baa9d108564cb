# config.mk -- settings a packager or user may override on the command line.

PREFIX   ?= /usr/local
BINDIR   ?= $(PREFIX)/bin
MANDIR   ?= $(PREFIX)/share/man
SHAREDIR ?= $(PREFIX)/share/gonio
LIBDIR   ?= $(PREFIX)/lib
INCLUDEDIR ?= $(PREFIX)/include
PKGCONFIGDIR ?= $(LIBDIR)/pkgconfig

# CC and AR have built-in defaults in GNU make, so `?=` would never apply:
# set them only while they still hold those defaults, leaving `make CC=clang`
# and CC from the environment in charge.
ifeq ($(origin CC),default)
CC        = cc
endif
ifeq ($(origin AR),default)
AR        = ar
endif
CFLAGS   ?= -O2 -g
LDFLAGS  ?=

# Warnings are errors for the project's own build; `make WERROR=` drops that.
WERROR   ?= -Werror
WARN      = -std=c11 -pedantic -Wall -Wextra -Wshadow -Wstrict-prototypes \
	    -Wmissing-prototypes -Wwrite-strings -Wdouble-promotion -Wundef \
	    -Wformat=2 -Wvla $(WERROR)

SANITIZE  = -fsanitize=address,undefined -fno-sanitize-recover=all \
	    -fno-omit-frame-pointer
