/* minimal stand-in for RYUON's libiter.h: libstokes' stokes.c only needs the
 * iterative-solver handle type and its constructor/destructor, which the reference
 * driver never uses (the linear algebra is done in numpy). */
#ifndef _LIBITER_STUB_H_
#define _LIBITER_STUB_H_
#include <stdio.h>
struct iter { char *solver; int max; int restart; double eps; int debug; FILE *out; };
struct iter *iter_init (const char *solver, int max, int restart, double eps,
                        int n, double *guess, int flag_guess, int debug, FILE *out);
void iter_free (struct iter *it);
#endif
