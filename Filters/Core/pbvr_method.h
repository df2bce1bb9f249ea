/* The sampling methods: one table, one numbering, for the core, the
 * ParaView filter (its SamplingMethod property), pbvr-bench and the tests.
 *
 * Each entry: the enum symbol; its number, which is also the ParaView
 * property's value; the command-line key (pbvr-bench --method, the tests);
 * the user's label in ParaView; whether ParaView offers it (1) or only the
 * core and the benchmark do (0). The paper's techniques: LAYERED_PAPER is
 * its layered sampling T1 (sections 3.1 to 3.3, every pass choosing from one
 * pre-generated set), LAYERED the same with independent passes (a shifted
 * box per cell and pass, pbvr_layered.h), PREVIOUS its T2 (uniform points,
 * the count from ρ at the mean value), METROPOLIS T2's count with a
 * Metropolis chain's placement, EXACT the analytic count and exact draws
 * (pbvr_exact.h), MONTECARLO the Monte Carlo estimate of its figure 2.
 *
 * Keep one entry per line, in this shape: the build reads the table with a
 * regular expression to write the ParaView XML's entries.
 */
#ifndef PBVR_METHOD_H
#define PBVR_METHOD_H

#ifdef __cplusplus
extern "C" {
#endif

/* clang-format off */
#define PBVR_METHOD_TABLE(X)                                   \
  X(PBVR_LAYERED, 0, "layered", "Layered", 1)                   \
  X(PBVR_EXACT, 1, "exact", "Exact", 1)                         \
  X(PBVR_PREVIOUS, 2, "previous", "Previous", 1)                \
  X(PBVR_METROPOLIS, 3, "metropolis", "Metropolis", 1)          \
  X(PBVR_LAYERED_PAPER, 4, "layered-paper", "Layered (paper)", 1) \
  X(PBVR_MONTECARLO, 5, "montecarlo", "Monte Carlo", 0)
/* clang-format on */

typedef enum pbvr_method
{
#define PBVR_METHOD_ENUM(symbol, number, key, label, offered) symbol = number,
  PBVR_METHOD_TABLE(PBVR_METHOD_ENUM)
#undef PBVR_METHOD_ENUM
} pbvr_method;

/* The number of methods: they are numbered 0 .. PBVR_METHOD_COUNT - 1. */
enum
{
#define PBVR_METHOD_ONE(symbol, number, key, label, offered) +1
  PBVR_METHOD_COUNT = 0 PBVR_METHOD_TABLE(PBVR_METHOD_ONE)
#undef PBVR_METHOD_ONE
};

/* The command-line key ("layered", "layered-paper", ...); "unknown" for a
 * number outside the table. */
const char* pbvr_method_name(pbvr_method method);
/* The method of a key; -1 for an unknown key. */
int pbvr_method_from_name(const char* name);
/* The user's label in ParaView ("Layered (paper)", ...); "unknown" outside the table. */
const char* pbvr_method_label(pbvr_method method);
/* The method of a label; -1 for an unknown label. */
int pbvr_method_from_label(const char* label);
/* 1 when ParaView offers the method, 0 when it does not or it is not in the table. */
int pbvr_method_offered(pbvr_method method);

#ifdef __cplusplus
}
#endif

#endif
