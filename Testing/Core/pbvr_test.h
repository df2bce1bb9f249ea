/* The checks of the core's tests: each prints file:line, the expression and
 * the values when it fails, and counts the failure; PBVR_TEST_END makes
 * main return 1 when any check failed. A small generator of the tests' own
 * random inputs (SplitMix64, independent of the library's streams) too.
 */
#ifndef PBVR_TEST_H
#define PBVR_TEST_H

typedef long double ld; /* the precision of the reference quadrature */

#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

static int pbvr_test_failures = 0;

/* Prints at most 40 failures; counts all of them. */
static void pbvr_test_fail(const char* file, int line, const char* fmt, ...)
{
  ++pbvr_test_failures;
  if (pbvr_test_failures > 40)
  {
    if (pbvr_test_failures == 41)
      fprintf(stderr, "(further failures not printed)\n");
    return;
  }
  fprintf(stderr, "%s:%d: FAILED: ", file, line);
  va_list ap;
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
}

#define CHECK(cond)                                                                                \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
      pbvr_test_fail(__FILE__, __LINE__, "%s", #cond);                                             \
  } while (0)

/* A condition with a formatted explanation. */
#define CHECK_MSG(cond, ...)                                                                       \
  do                                                                                               \
  {                                                                                                \
    if (!(cond))                                                                                   \
    {                                                                                              \
      pbvr_test_fail(__FILE__, __LINE__, "%s", #cond);                                             \
      if (pbvr_test_failures <= 40)                                                                \
      {                                                                                            \
        fprintf(stderr, "    ");                                                                   \
        fprintf(stderr, __VA_ARGS__);                                                              \
        fputc('\n', stderr);                                                                       \
      }                                                                                            \
    }                                                                                              \
  } while (0)

#define CHECK_INT(a, b)                                                                            \
  do                                                                                               \
  {                                                                                                \
    long long a_ = (long long)(a), b_ = (long long)(b);                                            \
    if (a_ != b_)                                                                                  \
      pbvr_test_fail(__FILE__, __LINE__, "%s == %s: %lld vs %lld", #a, #b, a_, b_);                \
  } while (0)

/* Exact equality of doubles. */
#define CHECK_DBL(a, b)                                                                            \
  do                                                                                               \
  {                                                                                                \
    double a_ = (double)(a), b_ = (double)(b);                                                     \
    if (!(a_ == b_))                                                                               \
      pbvr_test_fail(__FILE__, __LINE__, "%s == %s: %.17g vs %.17g (diff %.3g)", #a, #b, a_, b_,   \
        a_ - b_);                                                                                  \
  } while (0)

/* |a - b| <= tol. */
#define CHECK_NEAR(a, b, tol)                                                                      \
  do                                                                                               \
  {                                                                                                \
    double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                                 \
    if (!(fabs(a_ - b_) <= t_))                                                                    \
      pbvr_test_fail(__FILE__, __LINE__, "|%s - %s| <= %s: %.17g vs %.17g (diff %.3g, tol %.3g)",  \
        #a, #b, #tol, a_, b_, a_ - b_, t_);                                                        \
  } while (0)

/* |a - b| <= tol |b|: b is the reference. */
#define CHECK_REL(a, b, tol)                                                                       \
  do                                                                                               \
  {                                                                                                \
    double a_ = (double)(a), b_ = (double)(b), t_ = (double)(tol);                                 \
    if (!(fabs(a_ - b_) <= t_ * fabs(b_)))                                                         \
      pbvr_test_fail(__FILE__, __LINE__,                                                           \
        "|%s - %s| <= %s |ref|: %.17g vs %.17g (rel diff %.3g, tol %.3g)", #a, #b, #tol, a_, b_,   \
        b_ != 0.0 ? (a_ - b_) / b_ : a_ - b_, t_);                                                 \
  } while (0)

#define PBVR_TEST_END()                                                                            \
  do                                                                                               \
  {                                                                                                \
    if (pbvr_test_failures)                                                                        \
    {                                                                                              \
      fprintf(stderr, "%d check(s) failed\n", pbvr_test_failures);                                 \
      return 1;                                                                                    \
    }                                                                                              \
    printf("all checks passed\n");                                                                 \
    return 0;                                                                                      \
  } while (0)

/* The tests' own random inputs. */
typedef struct test_rng
{
  uint64_t s;
} test_rng;

static inline uint64_t test_next(test_rng* r)
{
  uint64_t z = (r->s += UINT64_C(0x9E3779B97F4A7C15));
  z = (z ^ (z >> 30)) * UINT64_C(0xBF58476D1CE4E5B9);
  z = (z ^ (z >> 27)) * UINT64_C(0x94D049BB133111EB);
  return z ^ (z >> 31);
}

/* Uniform in [0, 1). */
static inline double test_uniform(test_rng* r)
{
  return (double)(test_next(r) >> 11) * 0x1.0p-53;
}

static inline double test_range(test_rng* r, double a, double b)
{
  return a + (b - a) * test_uniform(r);
}

/* The Kolmogorov-Smirnov statistic of n values (sorted in place) against
 * the CDF `cdf` (NULL: U(0, 1)). */
static int test_compare_double(const void* a, const void* b)
{
  double x = *(const double*)a, y = *(const double*)b;
  return (x > y) - (x < y);
}

static double test_ks(double* v, size_t n, double (*cdf)(double))
{
  qsort(v, n, sizeof(double), test_compare_double);
  double d = 0.0;
  for (size_t i = 0; i < n; ++i)
  {
    double F = cdf ? cdf(v[i]) : (v[i] < 0.0 ? 0.0 : v[i] > 1.0 ? 1.0 : v[i]);
    double lo = F - (double)i / (double)n, hi = (double)(i + 1) / (double)n - F;
    if (lo > d)
      d = lo;
    if (hi > d)
      d = hi;
  }
  return d;
}

/* Asymptotic two-sided KS critical value of sqrt(n) D at significance 0.001:
 * sqrt(-ln(0.001 / 2) / 2). */
#define PBVR_KS_CRIT_0001 1.9495

/* The 24 permutations of (0, 1, 2, 3); returns 24. */
static int test_permutations4(int out[24][4])
{
  int n = 0;
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b)
      for (int c = 0; c < 4; ++c)
        for (int d = 0; d < 4; ++d)
          if (a != b && a != c && a != d && b != c && b != d && c != d)
          {
            out[n][0] = a;
            out[n][1] = b;
            out[n][2] = c;
            out[n][3] = d;
            ++n;
          }
  return n;
}

#endif
