/* pnpkit version: the one place the version is written.
 * CMake reads these three macros for the project version and the SOVERSION. */
#ifndef PNPKIT_VERSION_H
#define PNPKIT_VERSION_H

#define PNP_VERSION_MAJOR 0
#define PNP_VERSION_MINOR 1
#define PNP_VERSION_PATCH 0

#define PNP_VERSION_STR_(x) #x
#define PNP_VERSION_STR(x) PNP_VERSION_STR_(x)
#define PNP_VERSION_STRING \
  PNP_VERSION_STR(PNP_VERSION_MAJOR) "." PNP_VERSION_STR(PNP_VERSION_MINOR) "." PNP_VERSION_STR(PNP_VERSION_PATCH)

#endif
