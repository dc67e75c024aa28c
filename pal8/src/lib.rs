//! pal8: a PAL-8 assembler for the PDP-8 (work in progress, see issue 3).
