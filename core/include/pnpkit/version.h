/** @file
 * pnpkit version: the one place the version is written.
 * CMake reads these three macros for the project version and the SOVERSION. */
#ifndef PNPKIT_VERSION_H
#define PNPKIT_VERSION_H

#define PNP_VERSION_MAJOR 0  /**< major version: the shared library's SOVERSION */
#define PNP_VERSION_MINOR 1  /**< minor version */
#define PNP_VERSION_PATCH 0  /**< patch version */

#define PNP_VERSION_STR_(x) #x                  /**< x as a string literal */
#define PNP_VERSION_STR(x) PNP_VERSION_STR_(x)  /**< x, macro-expanded, as a string literal */
/** "MAJOR.MINOR.PATCH", the version of this header (pnp_version() gives the library's). */
#define PNP_VERSION_STRING \
  PNP_VERSION_STR(PNP_VERSION_MAJOR) "." PNP_VERSION_STR(PNP_VERSION_MINOR) "." PNP_VERSION_STR(PNP_VERSION_PATCH)

#endif
