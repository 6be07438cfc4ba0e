# Builds libclinear.so (Linux) or libclinear.dylib (macOS) next to clinear.c.
# The whole build is one compiler line; this file only saves typing it:
#   cc -shared -fPIC -O2 -I../../api/include -o libclinear.so clinear.c
CC ?= cc
CFLAGS ?= -std=c11 -O2 -Wall -Wextra
ifeq ($(shell uname -s),Darwin)
LIB = libclinear.dylib
SHARED = -dynamiclib
else
LIB = libclinear.so
SHARED = -shared -fPIC
endif

$(LIB): clinear.c ../../api/include/rpfc_plugin.h
	$(CC) $(CFLAGS) $(SHARED) -I../../api/include -o $@ clinear.c

clean:
	rm -f $(LIB)

.PHONY: clean
