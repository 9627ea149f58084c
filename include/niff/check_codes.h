/* Codes of the checker's rules; see niff/codes.h for the format. */
#ifndef NIFF_CHECK_CODES_H
#define NIFF_CHECK_CODES_H

#define NIFF_CHECK_CODES(X)                                                           \
    X(WRITE_REFUSED, 300, ERROR, "the writer refuses a model that fails the checks")

#endif
