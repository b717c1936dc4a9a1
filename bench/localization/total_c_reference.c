/* A plain C transcription of ToTal, Algorithm 1 of Pierlot & Van Droogenbroeck (IEEE T-RO
 * 30(3), 2014), written from the paper's description: tan-based cotangents, B2 as origin, the
 * heading from B1 with atan2 (eq. (28)). The baseline of bench_total: it does everything per
 * call, as the paper's benchmark does, and has no special-case handling beyond D = 0. */
#include <math.h>

/* Beacons b = {x1, y1, x2, y2, x3, y3} (m), bearings phi_i (rad, counter-clockwise). Writes the
 * pose and returns 1; returns 0 when D = 0 (robot concyclic with the beacons). */
int total_c_reference(const double b[6], double phi1, double phi2, double phi3, double* x,
                      double* y, double* theta) {
  /* Step 1: B2 as origin. */
  const double x1 = b[0] - b[2], y1 = b[1] - b[3];
  const double x3 = b[4] - b[2], y3 = b[5] - b[3];
  /* Step 2: the two cotangents, and the third by eq. (14). */
  const double t12 = 1.0 / tan(phi2 - phi1);
  const double t23 = 1.0 / tan(phi3 - phi2);
  const double t31 = (1.0 - t12 * t23) / (t12 + t23);
  /* Step 3: modified circle centres. */
  const double x12 = x1 + t12 * y1, y12 = y1 - t12 * x1;
  const double x23 = x3 - t23 * y3, y23 = y3 + t23 * x3;
  const double x31 = (x3 + x1) + t31 * (y3 - y1), y31 = (y3 + y1) - t31 * (x3 - x1);
  /* Step 4. */
  const double k31 = x1 * x3 + y1 * y3 + t31 * (x1 * y3 - x3 * y1);
  /* Step 5. */
  const double d = (x12 - x23) * (y23 - y31) - (y12 - y23) * (x23 - x31);
  if (d == 0.0) return 0;
  /* Step 6. */
  const double inv_d = 1.0 / d;
  *x = b[2] + k31 * (y12 - y23) * inv_d;
  *y = b[3] + k31 * (x23 - x12) * inv_d;
  /* Step 7, eq. (28) with B1. */
  *theta = atan2(b[1] - *y, b[0] - *x) - phi1;
  return 1;
}
