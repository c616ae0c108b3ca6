# Builds axisymkins.so with LinuxCNC's own rules (Makefile.modinc of
# linuxcnc-uspace-dev), linked with axisym's static C library. Run by
# ./build; by hand:
#   make -C BUILD_DIR -f integrations/linuxcnc/Makefile SRC=... INCLUDE=... LIB=...
MODINC ?= /usr/share/linuxcnc/Makefile.modinc
VPATH = $(SRC)

obj-m += axisymkins.o
include $(MODINC)

EXTRA_CFLAGS += -I$(INCLUDE) -std=gnu99 -Wall -Wextra -Werror
axisymkins.so: $(LIB)
