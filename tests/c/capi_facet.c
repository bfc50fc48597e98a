/*
 * capi_facet.c: the six-node facet element of the hfdem C ABI
 * (hfdem_facet_f64, hfdem_facet_f32) called as a host code would, for
 * tests/tests/capi_facet.rs.
 *
 * Usage: capi_facet
 *
 * A right triangle of legs 1 mm (area 0.5 mm^2) in z = 0 with the paper's
 * law: a uniform normal opening d below onset gives K1 d A on side B,
 * equal and opposite on A, in both rules and precisions; a rigid rotation
 * of both sides opens nothing; a mode I opening past 2 G1c / sigma_0 in
 * 100 steps fails every point and dissipates G1c A; the pair stiffness is
 * K1 A / 3; bad calls fail and write nothing. Prints "check NAME ok|FAIL"
 * and "N passed, N failed"; exit status 0 unless a check fails. Also
 * prints "FACET" lines (a mixed-mode facet's outputs as bit patterns) for
 * the Rust test to compare with hfdem_kernel::element::facet.
 */
#include "hfdem.h"

#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static int passed = 0, failed = 0;

static void check(const char *name, int ok) {
  printf("check %s %s\n", name, ok ? "ok" : "FAIL");
  if (ok) passed++;
  else failed++;
}

static uint64_t bits64(double d) {
  uint64_t u;
  memcpy(&u, &d, sizeof u);
  return u;
}

static const double PROPS[8] = {4.6e7, 4.6e7, 440.0, 440.0, 0.04, 0.04, 2.0, 0.0};
static const double REF[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};

static void facet_in(HfdemFacetInF64 *in, double dz) {
  memset(in, 0, sizeof *in);
  memcpy(in->reference, REF, sizeof REF);
  for (int k = 3; k < 6; k++) in->displacement[3 * k + 2] = dz;
  in->strength = 440.0;
  in->scale = 1.0;
}

int main(void) {
  HfdemLawF64 law;
  HfdemLawF32 law32;
  float props32[8];
  for (int i = 0; i < 8; i++) props32[i] = (float)PROPS[i];
  check("init", hfdem_law_init_f64(&law, PROPS, HFDEM_NPROPS, NULL, 0) == HFDEM_OK &&
                    hfdem_law_init_f32(&law32, props32, HFDEM_NPROPS, NULL, 0) == HFDEM_OK);

  /* Uniform opening below onset (delta_1^0 = 9.6e-6 mm). */
  double d = 1e-6;
  for (int rule = 0; rule < 2; rule++) {
    HfdemFacetInF64 in;
    HfdemFacetOutF64 out;
    facet_in(&in, d);
    int status = hfdem_facet_f64(&law, rule, &in, &out);
    double on_b = out.force[11] + out.force[14] + out.force[17];
    double on_a = out.force[2] + out.force[5] + out.force[8];
    double want = 4.6e7 * d * 0.5;
    check(rule ? "uniform_gauss" : "uniform_nodal",
          status == HFDEM_OK && fabs(on_b - want) < 1e-9 && fabs(on_a + want) < 1e-9 && fabs(out.area - 0.5) < 1e-15 &&
              fabs(out.pair_stiffness - 4.6e7 * 0.5 / 3.0) < 1e-6 && out.frame[2] == 1.0);
    HfdemFacetInF32 in32;
    HfdemFacetOutF32 out32;
    memset(&in32, 0, sizeof in32);
    for (int i = 0; i < 9; i++) in32.reference[i] = (float)REF[i];
    for (int k = 3; k < 6; k++) in32.displacement[3 * k + 2] = (float)d;
    in32.strength = 440.0f;
    in32.scale = 1.0f;
    status = hfdem_facet_f32(&law32, rule, &in32, &out32);
    float on_b32 = out32.force[11] + out32.force[14] + out32.force[17];
    check(rule ? "uniform_gauss_f32" : "uniform_nodal_f32", status == HFDEM_OK && fabs(on_b32 - want) < 1e-5 * want);
  }

  /* A rigid rotation of both sides by 30 degrees about x opens nothing. */
  {
    HfdemFacetInF64 in;
    HfdemFacetOutF64 out;
    facet_in(&in, 0.0);
    double s = 0.5, c = sqrt(0.75);
    for (int k = 0; k < 6; k++) {
      const double *p = &REF[3 * (k % 3)];
      in.displacement[3 * k + 0] = 0.0;
      in.displacement[3 * k + 1] = c * p[1] - s * p[2] - p[1];
      in.displacement[3 * k + 2] = s * p[1] + c * p[2] - p[2];
    }
    int status = hfdem_facet_f64(&law, HFDEM_RULE_NODAL, &in, &out);
    double big = 0.0;
    for (int i = 0; i < 18; i++) big = fmax(big, fabs(out.force[i]));
    check("rigid_rotation", status == HFDEM_OK && big < 1e-9);
  }

  /* Mode I to failure, the state carried in place of the input. */
  {
    HfdemFacetInF64 in;
    HfdemFacetOutF64 out;
    double dc = 2.0 * 0.04 / 440.0;
    facet_in(&in, 0.0);
    int ok = 1;
    for (int i = 1; i <= 100; i++) {
      for (int k = 3; k < 6; k++) in.displacement[3 * k + 2] = 1.1 * dc * i / 100.0;
      ok &= hfdem_facet_f64(&law, HFDEM_RULE_NODAL, &in, &out) == HFDEM_OK;
      memcpy(in.state, out.state, sizeof in.state);
    }
    check("mode_I_failure", ok && out.state[1] == 1.0 && out.state[4] == 1.0 && out.state[7] == 1.0 &&
                                fabs(out.dissipated - 0.04 * 0.5) < 1e-12 && out.force[11] == 0.0);
  }

  /* Bad calls: nothing written. */
  {
    HfdemFacetInF64 in;
    HfdemFacetOutF64 out;
    facet_in(&in, d);
    memset(&out, 0x5a, sizeof out);
    HfdemLawF64 blank;
    memset(&blank, 0, sizeof blank);
    int s1 = hfdem_facet_f64(NULL, 0, &in, &out);
    int s2 = hfdem_facet_f64(&blank, 0, &in, &out);
    int s3 = hfdem_facet_f64(&law, 2, &in, &out);
    int s4 = hfdem_facet_f64(&law, 0, NULL, &out);
    int s5 = hfdem_facet_f64(&law, 0, &in, NULL);
    unsigned char *bytes = (unsigned char *)&out;
    int untouched = 1;
    for (size_t i = 0; i < sizeof out; i++) untouched &= bytes[i] == 0x5a;
    check("bad_calls_fail_untouched", s1 == HFDEM_FAILED && s2 == HFDEM_FAILED && s3 == HFDEM_FAILED &&
                                          s4 == HFDEM_FAILED && s5 == HFDEM_FAILED && untouched);
    /* A degenerate facet: every point rejected, finite zero forces. */
    in.reference[6] = 2.0;
    in.reference[7] = 0.0;
    int s6 = hfdem_facet_f64(&law, HFDEM_RULE_GAUSS, &in, &out);
    int finite = 1;
    for (int i = 0; i < 18; i++) finite &= out.force[i] == 0.0;
    check("degenerate_unreliable", s6 == HFDEM_UNRELIABLE && out.n_rejected == 3 && finite);
  }

  /* A mixed-mode facet for the Rust comparison (Gauss rule, K1 != K2). */
  {
    const double props[8] = {4.6e7, 2.0e7, 440.0, 300.0, 0.04, 0.06, 2.0, 0.0};
    HfdemLawF64 mixed;
    hfdem_law_init_f64(&mixed, props, HFDEM_NPROPS, NULL, 0);
    HfdemFacetInF64 in;
    HfdemFacetOutF64 out;
    facet_in(&in, 0.0);
    const double ref[9] = {0.1, 0.2, 0.3, 1.2, 0.1, 0.4, 0.3, 0.9, 0.8};
    memcpy(in.reference, ref, sizeof ref);
    for (int step = 1; step <= 40; step++) {
      for (int k = 0; k < 6; k++)
        for (int i = 0; i < 3; i++)
          in.displacement[3 * k + i] = (k < 3 ? -1.0 : 1.0) * 3e-6 * step * (1.0 + 0.3 * i + 0.1 * k);
      hfdem_facet_f64(&mixed, HFDEM_RULE_GAUSS, &in, &out);
      memcpy(in.state, out.state, sizeof in.state);
      printf("FACET %d", step);
      for (int i = 0; i < 18; i++) printf(" %016" PRIx64, bits64(out.force[i]));
      for (int i = 0; i < 9; i++) printf(" %016" PRIx64, bits64(out.state[i]));
      printf(" %016" PRIx64 " %016" PRIx64 "\n", bits64(out.dissipated), bits64(out.pair_stiffness));
    }
  }
  printf("%d passed, %d failed\n", passed, failed);
  return failed == 0 ? 0 : 1;
}
