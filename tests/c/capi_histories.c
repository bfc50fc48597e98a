/*
 * capi_histories.c: drives the hfdem C ABI through kernel/include/hfdem.h
 * the way a host code would, for tests/tests/capi_histories.rs.
 *
 * Usage: capi_histories REFERENCE.tsv
 *
 * Reads the inputs of tests/reference/capi_histories.tsv (per step and
 * point: strength and opening as IEEE-754 bit patterns), integrates them
 *   f64pf: double, point-fastest arrays a[c * NP + p] (Abaqus VUMAT layout),
 *          separate old and new state arrays swapped every step;
 *   f64cf: double, component-fastest arrays a[p * 3 + c] (VUINTER, C structs),
 *          state updated in place, with every optional output;
 *   f32cf: float, as f64cf;
 * and prints one line per step and point:
 *   RUN step point t1 t2 t3 dmax D G failed
 * with the floats as hex bit patterns, for the Rust test to compare bit for
 * bit. Lines "check NAME ok|FAIL" report the C-side checks of statuses.
 * Exit status 0 unless the file cannot be read or a call fails.
 */
#include "hfdem.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#define NP 4
#define MAXSTEP 256

static double strength[NP];
static double opening[MAXSTEP][NP][3];
static int nsteps = 0;
static int failures = 0;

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

static uint32_t bits32(float f) {
  uint32_t u;
  memcpy(&u, &f, sizeof u);
  return u;
}

static void check(const char *name, int ok) {
  printf("check %s %s\n", name, ok ? "ok" : "FAIL");
  if (!ok) failures++;
}

static int read_reference(const char *path) {
  FILE *f = fopen(path, "r");
  char line[1024];
  if (!f) return 0;
  while (fgets(line, sizeof line, f)) {
    int step, point;
    uint64_t s, d[3];
    if (line[0] == '#') continue;
    if (sscanf(line, "%d %d %" SCNx64 " %" SCNx64 " %" SCNx64 " %" SCNx64, &step, &point, &s, &d[0], &d[1],
               &d[2]) != 6)
      continue;
    if (step < 0 || step >= MAXSTEP || point < 0 || point >= NP) return 0;
    strength[point] = from_bits(s);
    for (int c = 0; c < 3; c++) opening[step][point][c] = from_bits(d[c]);
    if (step + 1 > nsteps) nsteps = step + 1;
  }
  fclose(f);
  return nsteps > 0;
}

/* Table 1 of the paper with the shear defaults of docs/theory.md, linear softening. */
static const double PROPS[HFDEM_NPROPS] = {4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0};

static void run_f64_point_fastest(const HfdemLawF64 *law) {
  double op[3 * NP], old_state[3 * NP] = {0}, new_state[3 * NP], tr[3 * NP];
  double *sold = old_state, *snew = new_state;
  int32_t failed[NP];
  for (int step = 0; step < nsteps; step++) {
    for (int p = 0; p < NP; p++)
      for (int c = 0; c < 3; c++) op[c * NP + p] = opening[step][p][c];
    HfdemBlockF64 b;
    memset(&b, 0, sizeof b);
    b.nblock = NP;
    b.strength = (HfdemInF64){strength, 1, 0};
    b.opening = (HfdemInF64){op, 1, NP};
    b.state_old = (HfdemInF64){sold, 1, NP};
    b.state_new = (HfdemOutF64){snew, 1, NP};
    b.traction = (HfdemOutF64){tr, 1, NP};
    b.failed = (HfdemOutI32){failed, 1};
    HfdemReport report;
    int status = hfdem_integrate_f64(law, &b, &report);
    if (status != HFDEM_OK || report.n_ok != NP) failures++;
    for (int p = 0; p < NP; p++)
      printf("f64pf %d %d %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64
             " %d\n",
             step, p, bits64(tr[p]), bits64(tr[NP + p]), bits64(tr[2 * NP + p]), bits64(snew[p]),
             bits64(snew[NP + p]), bits64(snew[2 * NP + p]), failed[p]);
    double *t = sold;
    sold = snew;
    snew = t;
  }
}

static void run_f64_comp_fastest(const HfdemLawF64 *law) {
  double op[NP][3], state[NP][3] = {{0}}, tr[NP][3], diss[NP], dt[NP];
  int32_t failed[NP];
  for (int step = 0; step < nsteps; step++) {
    memcpy(op, opening[step], sizeof op);
    HfdemBlockF64 b = {
        .nblock = NP,
        .strength = {strength, 1, 0},
        .opening = {&op[0][0], 3, 1},
        .state_old = {&state[0][0], 3, 1},
        .state_new = {&state[0][0], 3, 1},
        .traction = {&tr[0][0], 3, 1},
        .failed = {failed, 1},
        .dissipated = {diss, 1, 0},
        .dt_factor = {dt, 1, 0},
    };
    int status = hfdem_integrate_f64(law, &b, NULL);
    if (status != HFDEM_OK) failures++;
    for (int p = 0; p < NP; p++) {
      if (bits64(diss[p]) != bits64(state[p][2])) failures++;
      if (!(dt[p] > 0.0) || fabs(dt[p] * sqrt(PROPS[0]) - 1.0) > 1e-15) failures++;
      printf("f64cf %d %d %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64 " %016" PRIx64
             " %d\n",
             step, p, bits64(tr[p][0]), bits64(tr[p][1]), bits64(tr[p][2]), bits64(state[p][0]),
             bits64(state[p][1]), bits64(state[p][2]), failed[p]);
    }
  }
}

static void run_f32_comp_fastest(void) {
  float props[HFDEM_NPROPS], str[NP], op[NP][3], state[NP][3] = {{0}}, tr[NP][3];
  int32_t failed[NP];
  char msg[128];
  HfdemLawF32 law;
  for (int i = 0; i < HFDEM_NPROPS; i++) props[i] = (float)PROPS[i];
  for (int p = 0; p < NP; p++) str[p] = (float)strength[p];
  if (hfdem_law_init_f32(&law, props, HFDEM_NPROPS, msg, sizeof msg) != HFDEM_OK) {
    fprintf(stderr, "hfdem_law_init_f32: %s\n", msg);
    failures++;
    return;
  }
  for (int step = 0; step < nsteps; step++) {
    for (int p = 0; p < NP; p++)
      for (int c = 0; c < 3; c++) op[p][c] = (float)opening[step][p][c];
    HfdemBlockF32 b = {
        .nblock = NP,
        .strength = {str, 1, 0},
        .opening = {&op[0][0], 3, 1},
        .state_old = {&state[0][0], 3, 1},
        .state_new = {&state[0][0], 3, 1},
        .traction = {&tr[0][0], 3, 1},
        .failed = {failed, 1},
    };
    if (hfdem_integrate_f32(&law, &b, NULL) != HFDEM_OK) failures++;
    for (int p = 0; p < NP; p++)
      printf("f32cf %d %d %08" PRIx32 " %08" PRIx32 " %08" PRIx32 " %08" PRIx32 " %08" PRIx32 " %08" PRIx32 " %d\n",
             step, p, bits32(tr[p][0]), bits32(tr[p][1]), bits32(tr[p][2]), bits32(state[p][0]),
             bits32(state[p][1]), bits32(state[p][2]), failed[p]);
  }
}

static void statuses(void) {
  HfdemLawF64 law;
  char msg[16];
  double props[HFDEM_NPROPS];
  memcpy(props, PROPS, sizeof props);

  check("nstatev", hfdem_nstatev() == HFDEM_NSTATEV && HFDEM_NSTATEV == 3);
  check("nprops", hfdem_nprops() == HFDEM_NPROPS);
  check("version", strlen(hfdem_version()) > 0);
  /* Wrong count: fails, and the message is truncated and NUL-terminated. */
  memset(msg, 'x', sizeof msg);
  check("nprops_wrong", hfdem_law_init_f64(&law, props, 7, msg, sizeof msg) == HFDEM_FAILED &&
                            msg[sizeof msg - 1] == '\0' && strlen(msg) == sizeof msg - 1);
  props[2] = NAN;
  check("nan_prop", hfdem_law_init_f64(&law, props, HFDEM_NPROPS, NULL, 0) == HFDEM_FAILED);
  props[2] = PROPS[2];
  check("null_law_init", hfdem_law_init_f64(NULL, props, HFDEM_NPROPS, msg, sizeof msg) == HFDEM_FAILED);
  check("init_ok", hfdem_law_init_f64(&law, props, HFDEM_NPROPS, msg, sizeof msg) == HFDEM_OK && msg[0] == '\0');
  HfdemBlockF64 empty;
  memset(&empty, 0, sizeof empty);
  HfdemReport report;
  check("nblock_zero", hfdem_integrate_f64(&law, &empty, &report) == HFDEM_OK && report.error == 0);
  empty.nblock = 1;
  check("null_arrays", hfdem_integrate_f64(&law, &empty, &report) == HFDEM_FAILED &&
                           report.error == HFDEM_ERROR_NULL_ARRAY);
  check("null_law", hfdem_integrate_f64(NULL, &empty, &report) == HFDEM_FAILED &&
                        report.error == HFDEM_ERROR_NULL_LAW);
  check("null_block", hfdem_integrate_f64(&law, NULL, NULL) == HFDEM_FAILED);
  /* A NaN opening is reported as unreliable, the state is kept. */
  double s = 440.0, op[3] = {NAN, 0.0, 0.0}, st[3] = {1e-6, 0.0, 0.0}, tr[3] = {1.0, 1.0, 1.0};
  HfdemBlockF64 one = {
      .nblock = 1,
      .strength = {&s, 0, 0},
      .opening = {op, 3, 1},
      .state_old = {st, 3, 1},
      .state_new = {st, 3, 1},
      .traction = {tr, 3, 1},
  };
  check("nan_opening", hfdem_integrate_f64(&law, &one, &report) == HFDEM_UNRELIABLE &&
                           report.n_non_finite == 1 && report.first_rejected == 0 && st[0] == 1e-6 &&
                           tr[0] == 0.0);
}

int main(int argc, char **argv) {
  HfdemLawF64 law;
  char msg[256];
  if (argc != 2 || !read_reference(argv[1])) {
    fprintf(stderr, "usage: capi_histories REFERENCE.tsv (readable, with data lines)\n");
    return 2;
  }
  if (hfdem_law_init_f64(&law, PROPS, HFDEM_NPROPS, msg, sizeof msg) != HFDEM_OK) {
    fprintf(stderr, "hfdem_law_init_f64: %s\n", msg);
    return 1;
  }
  printf("version %s nstatev %d\n", hfdem_version(), hfdem_nstatev());
  run_f64_point_fastest(&law);
  run_f64_comp_fastest(&law);
  run_f32_comp_fastest();
  statuses();
  return failures == 0 ? 0 : 1;
}
