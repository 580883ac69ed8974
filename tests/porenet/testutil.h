/* Shared by the porenet tests: PETSc under cmocka. */
#ifndef PN_TESTUTIL_H
#define PN_TESTUTIL_H

#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include <cmocka.h>

#include "porenet.h"

#define OK(call) assert_int_equal((int)(call), 0)

/* Expect a PETSc error, silently. */
static inline PetscErrorCode expect_error_begin(void)
{
  return PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
}
#define FAILS(call)                     \
  do {                                  \
    PetscErrorCode e_;                  \
    OK(expect_error_begin());           \
    e_ = (call);                        \
    OK(PetscPopErrorHandler());         \
    assert_int_not_equal((int)e_, 0);   \
  } while (0)

/* Expect a PETSc error whose message contains the given text. */
#define FAILS_WITH(call, text)                                   \
  do {                                                           \
    PetscErrorCode e_;                                           \
    const char    *generic_;                                     \
    char          *specific_ = NULL;                             \
    OK(expect_error_begin());                                    \
    e_ = (call);                                                 \
    OK(PetscPopErrorHandler());                                  \
    assert_int_not_equal((int)e_, 0);                            \
    PetscErrorMessage(e_, &generic_, &specific_);                \
    assert_non_null(specific_);                                  \
    assert_non_null(strstr(specific_, text));                    \
  } while (0)

/* Network on a pack with the default options and the pack's box. */
static inline PnNetwork network_on(const PnPack *pack)
{
  PnNetwork net;
  OK(PnNetworkCreate(&net));
  OK(PnNetworkSetDisks(net, pack->n, pack->disk));
  if (pack->has_box) OK(PnNetworkSetBox(net, pack->box));
  OK(PnNetworkSetFromOptions(net));
  return net;
}

static inline int run_with_petsc(int argc, char **argv, const char *name, const struct CMUnitTest *tests, size_t n)
{
  int rc;
  if (PetscInitialize(&argc, &argv, NULL, NULL)) return 1;
  rc = _cmocka_run_group_tests(name, tests, n, NULL, NULL);
  PetscFinalize();
  return rc;
}
#define RUN(tests) run_with_petsc(argc, argv, #tests, tests, sizeof(tests) / sizeof(tests[0]))

#endif
