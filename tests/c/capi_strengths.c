/*
 * capi_strengths.c: the Eq. (8) facet strengths and the stable-step helper
 * of the hfdem C ABI, called as a host code would, for
 * tests/tests/capi_strengths.rs.
 *
 * Usage: capi_strengths REFERENCE.tsv
 *
 * REFERENCE.tsv (tests/reference/capi_strengths.tsv) holds rows
 *   set seed first area_bits strength_bits
 * (set 0: Table 1, m_a = -11; set 1: m_a = +11; the doubles as IEEE-754
 * bit patterns in hex). For every row the program asks for the strength
 * of facet `first` alone and compares bit for bit; for every run of rows
 * of one set and seed with consecutive facet numbers it asks once for the
 * whole run and compares again. Lines "check NAME ok|FAIL" report these
 * and the statuses of bad calls; the last line is "N passed, N failed".
 * Exit status 0 unless a check fails or the file cannot be read.
 */
#include "hfdem.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define MAXROW 512

static const double PARAMS[2][HFDEM_NWEIBULL] = {
    {11.0, 440.0, 0.013, -11.0},
    {11.0, 440.0, 0.013, 11.0},
};

static int set_of[MAXROW];
static uint64_t seed_of[MAXROW], first_of[MAXROW];
static double area[MAXROW], want[MAXROW];
static int nrows = 0;
static int passed = 0, failed = 0;

static double from_bits(uint64_t u) {
  double d;
  memcpy(&d, &u, sizeof d);
  return d;
}

static uint64_t bits64(double d) {
  uint64_t u;
  memcpy(&u, &d, sizeof u);
  return u;
}

static void check(const char *name, int ok) {
  printf("check %s %s\n", name, ok ? "ok" : "FAIL");
  if (ok) passed++;
  else failed++;
}

static int read_reference(const char *path) {
  FILE *f = fopen(path, "r");
  char line[512];
  if (!f) return 0;
  while (fgets(line, sizeof line, f)) {
    int set;
    uint64_t seed, first, a, s;
    if (line[0] == '#') continue;
    if (sscanf(line, "%d %" SCNu64 " %" SCNu64 " %" SCNx64 " %" SCNx64, &set, &seed, &first, &a, &s) != 5)
      continue;
    if (nrows == MAXROW || set < 0 || set > 1) break;
    set_of[nrows] = set;
    seed_of[nrows] = seed;
    first_of[nrows] = first;
    area[nrows] = from_bits(a);
    want[nrows] = from_bits(s);
    nrows++;
  }
  fclose(f);
  return nrows > 0;
}

static void check_rows(void) {
  int ok_single = 1, ok_runs = 1, runs = 0;
  for (int i = 0; i < nrows; i++) {
    double s = -1.0;
    int status = hfdem_facet_strengths(PARAMS[set_of[i]], HFDEM_NWEIBULL, seed_of[i], first_of[i], &area[i], 1,
                                       &s, NULL, 0);
    if (status != HFDEM_OK || bits64(s) != bits64(want[i])) {
      printf("row %d: status %d strength %.17g want %.17g\n", i, status, s, want[i]);
      ok_single = 0;
    }
  }
  check("each_row_alone", ok_single);
  for (int i = 0; i < nrows;) {
    int j = i + 1;
    while (j < nrows && set_of[j] == set_of[i] && seed_of[j] == seed_of[i] && first_of[j] == first_of[j - 1] + 1)
      j++;
    double s[MAXROW];
    int status = hfdem_facet_strengths(PARAMS[set_of[i]], HFDEM_NWEIBULL, seed_of[i], first_of[i], &area[i],
                                       (size_t)(j - i), s, NULL, 0);
    for (int k = i; k < j; k++)
      if (status != HFDEM_OK || bits64(s[k - i]) != bits64(want[k])) ok_runs = 0;
    runs++;
    i = j;
  }
  check("consecutive_runs_at_once", ok_runs && runs < nrows);
}

static void check_statuses(void) {
  char msg[160];
  double a[3] = {0.01, 0.0, 0.02};
  double s[3] = {7.0, 7.0, 7.0};
  double bad[HFDEM_NWEIBULL] = {11.0, NAN, 0.013, -11.0};
  int status;

  status = hfdem_facet_strengths(NULL, HFDEM_NWEIBULL, 1, 0, a, 1, s, msg, sizeof msg);
  check("null_params_fail", status == HFDEM_FAILED && strstr(msg, "parameter") != NULL);
  status = hfdem_facet_strengths(PARAMS[0], 3, 1, 0, a, 1, s, msg, sizeof msg);
  check("nparams_fails", status == HFDEM_FAILED && strstr(msg, "nparams") != NULL);
  status = hfdem_facet_strengths(bad, HFDEM_NWEIBULL, 1, 0, a, 1, s, msg, sizeof msg);
  check("nan_sigma0_named", status == HFDEM_FAILED && strstr(msg, "params[1]") != NULL);
  status = hfdem_facet_strengths(PARAMS[0], HFDEM_NWEIBULL, 1, 0, a, 3, s, msg, sizeof msg);
  check("zero_area_named_nothing_written",
        status == HFDEM_FAILED && strstr(msg, "area[1]") != NULL && s[0] == 7.0 && s[2] == 7.0);
  status = hfdem_facet_strengths(PARAMS[0], HFDEM_NWEIBULL, 1, UINT64_MAX, a, 2, s, msg, sizeof msg);
  check("numbering_overflow_fails", status == HFDEM_FAILED && strstr(msg, "overflow") != NULL);
  status = hfdem_facet_strengths(PARAMS[0], HFDEM_NWEIBULL, 1, 0, NULL, 0, NULL, msg, sizeof msg);
  check("empty_ok", status == HFDEM_OK && msg[0] == '\0');

  /* The stable step: 2 sqrt(m1 m2 / ((m1 + m2) k)), k = K1 for the paper's law. */
  const double props[8] = {4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0};
  struct HfdemLawF64 law;
  status = hfdem_law_init_f64(&law, props, HFDEM_NPROPS, NULL, 0);
  double m1 = 2.0e-10, m2 = 3.0e-10;
  double dt = hfdem_stable_step_f64(&law, 0.5, m1, m2);
  double expected = 2.0 * sqrt(m1 * m2 / ((m1 + m2) * 4.6e7));
  check("stable_step_value", status == HFDEM_OK && fabs(dt - expected) <= 1e-15 * expected);
  check("stable_step_null_law_nan", isnan(hfdem_stable_step_f64(NULL, 0.0, m1, m2)));
  check("stable_step_bad_mass_nan", isnan(hfdem_stable_step_f64(&law, 0.0, -m1, m2)));
  check("stable_step_bad_damage_nan", isnan(hfdem_stable_step_f64(&law, 1.5, m1, m2)));
}

int main(int argc, char **argv) {
  if (argc != 2 || !read_reference(argv[1])) {
    fprintf(stderr, "usage: capi_strengths REFERENCE.tsv (a readable file with rows)\n");
    return 2;
  }
  check_rows();
  check_statuses();
  printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
