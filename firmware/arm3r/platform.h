// Portability for the plain-C++ core: builds for the AVR and on the host (tests, fuzzing).
#ifndef ARM3R_PLATFORM_H
#define ARM3R_PLATFORM_H

#include <stdint.h>
#include <stddef.h>

#ifdef __AVR__
#include <avr/pgmspace.h>
#define ARM3R_PGM_BYTE(p) pgm_read_byte(p)
#else
#define PROGMEM
#define PSTR(s) (s)
#define ARM3R_PGM_BYTE(p) (*(const uint8_t *)(p))
#endif

#endif
