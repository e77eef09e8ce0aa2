/* Reference driver around RYUON libstokes (kichiki/libstokes) for stokesbed.
 * Only thin glue lives here; the physics comes from libstokes:
 *   - stokes_init / stokes_set_np / stokes_set_l / stokes_set_xi / stokes_set_pos (stokes.c)
 *   - make_matrix_mob_ewald_3all (ewald.c): Beenakker Ewald-summed RPY mobility, F or FT
 *   - twobody_scalars_res (twobody.c; Jeffrey & Onishi 1984 exact two-sphere resistance,
 *     lubrication form with the XA.c/YA.c/... coefficient tables), or scalar_two_body_res
 *     (two-body-res.c, the fixed-order version libstokes' own lub matrices use)
 *   - scalar_minv_f / scalar_minv_ft (f.c / ft.c): inverse two-sphere RPY mobility (R2B-inf)
 *   - matrix_f_ij / matrix_ft_ij (f.c / ft.c): tensor assembly along e
 * The pair assembly mirrors libstokes' matrix_lub_f_2b / matrix_lub_ft_2b (f.c, ft.c),
 * except that e is the true unit vector d/|d| (libstokes divides d by the clamped distance)
 * and the image loop is done by the caller. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "stokes.h"
#include "ewald.h"
#include "f.h"
#include "ft.h"
#include "two-body-res.h"
#include "twobody.h"

/* libiter stand-ins (never called by this driver) */
struct iter *iter_init (const char *solver, int max, int restart, double eps,
                        int n, double *guess, int flag_guess, int debug, FILE *out)
{ (void)solver; (void)max; (void)restart; (void)eps; (void)n; (void)guess;
  (void)flag_guess; (void)debug; (void)out; return NULL; }
void iter_free (struct iter *it) { (void)it; }

/* version: 0 = F, 1 = FT */
void *ref_new (int version, int np, double lx, double ly, double lz,
               double xi, double ewald_eps)
{
  struct stokes *sys = stokes_init ();
  sys->version = version;
  stokes_set_np (sys, np, np);
  sys->periodic = 1;
  stokes_set_l (sys, lx, ly, lz);
  stokes_set_xi (sys, xi, ewald_eps);
  return sys;
}

void ref_info (void *p, double *out)
{
  struct stokes *sys = p;
  out[0] = sqrt (sys->rmax2); out[1] = sys->kmax;
  out[2] = sys->nr; out[3] = sys->nk;
  out[4] = sys->rmaxx; out[5] = sys->rmaxy; out[6] = sys->rmaxz;
  out[7] = sys->kmaxx; out[8] = sys->kmaxy; out[9] = sys->kmaxz;
}

void ref_free (void *p) { stokes_free ((struct stokes *)p); }

/* pos[np*3] (x,y,z), mat[n*n] row-major, n = 3 np (F) or 6 np (FT) */
void ref_mobility (void *p, const double *pos, double *mat)
{
  struct stokes *sys = p;
  stokes_set_pos (sys, pos);
  make_matrix_mob_ewald_3all (sys, mat);
}

/* libstokes' JO coefficient tables are enabled up to these orders (XA.c, YA.c, ...) */
static int lim (int n, int max) { int m = (n < max) ? n : max; if (m % 2) m--; return m; }

/* res2b[22] in libstokes' SD/dimensional (a = 1) order: XA11 XA12 YA11 YA12 YB11 YB12
 * XC11 XC12 YC11 YC12 ...
 * nmax == 0 : scalar_two_body_res (fixed-order closed form used by libstokes' lub matrices)
 * nmax <  0 : twobody_scalars_res (version, s, 1, 1, NULL, -nmax, lub form, dimensional)
 * nmax >  0 : twobody_[XY][ABC]_lub, each at min(nmax, the order its table is enabled to:
 *             XA 148, YA 140, YB 130, XC 150 (its table is zero beyond 150
 *             although it says 160), YC 150), then twobody_scale (a = 1). */
static void pair_scalars (int version, double s, int nmax, double *res2b)
{
  int k;
  for (k = 0; k < 22; k++) res2b[k] = 0.0;
  if (nmax == 0)
    scalar_two_body_res (s, res2b);
  else if (nmax < 0)
    twobody_scalars_res (version, s, 1.0, 1.0, NULL, -nmax, 1, 1, res2b);
  else
    {
      twobody_XA_lub (lim (nmax, 148), 1.0, s, res2b + 0, res2b + 1);
      twobody_YA_lub (lim (nmax, 140), 1.0, s, res2b + 2, res2b + 3);
      if (version > 0)
        {
          twobody_YB_lub (lim (nmax, 130), 1.0, s, res2b + 4, res2b + 5);
          twobody_XC_lub (lim (nmax, 150), 1.0, s, res2b + 6, res2b + 7);
          twobody_YC_lub (lim (nmax, 150), 1.0, s, res2b + 8, res2b + 9);
        }
      twobody_scale (version, res2b, 1.0, 1.0);
    }
}

/* two-sphere resistance scalars (exact, R2B-inf) at distance s, for checks.
 * out[0..9] = exact XA11 XA12 YA11 YA12 YB11 YB12 XC11 XC12 YC11 YC12,
 * out[10..19] = FT far-field (inverse FT RPY), out[20..23] = F far-field XA11 XA12 YA11 YA12 */
void ref_scalars (double s, int nmax, double *out)
{
  double r[22], inf[22];
  int k;
  pair_scalars (1, s, nmax, r);
  for (k = 0; k < 10; k++) out[k] = r[k];
  scalar_minv_ft (s, inf);
  for (k = 0; k < 10; k++) out[10 + k] = inf[k];
  scalar_minv_f (s, inf);
  for (k = 0; k < 4; k++) out[20 + k] = inf[k];
}

/* R2B - R2B-inf for the pair (sphere 1 at 0, sphere 2 at d), 2-sphere block matrix
 * out[n*n] with n = 6 (F: 2x3) or 12 (FT: 2x6), row-major, zeroed here.
 * distance clamped to smin in the scalar functions. */
void ref_lub_pair (int version, double dx, double dy, double dz,
                   double smin, int nmax, double *out)
{
  double r = sqrt (dx * dx + dy * dy + dz * dz);
  double ex = dx / r, ey = dy / r, ez = dz / r;
  double s = (r < smin) ? smin : r;
  double res2b[22], resinf[22];
  int n = (version == 0) ? 6 : 12;
  int k;
  for (k = 0; k < n * n; k++) out[k] = 0.0;
  pair_scalars (version, s, nmax, res2b);
  if (version == 0)
    {
      scalar_minv_f (s, resinf);
      double xa11 = res2b[0] - resinf[0], xa12 = res2b[1] - resinf[1];
      double ya11 = res2b[2] - resinf[2], ya12 = res2b[3] - resinf[3];
      matrix_f_ij (0, 0, ex, ey, ez, xa11, ya11, n, out);
      matrix_f_ij (0, 1, ex, ey, ez, xa12, ya12, n, out);
      matrix_f_ij (1, 1, -ex, -ey, -ez, xa11, ya11, n, out);
      matrix_f_ij (1, 0, -ex, -ey, -ez, xa12, ya12, n, out);
    }
  else
    {
      scalar_minv_ft (s, resinf);
      double d[10];
      for (k = 0; k < 10; k++) d[k] = res2b[k] - resinf[k];
      matrix_ft_ij (0, 0, ex, ey, ez, d[0], d[2], d[4], d[6], d[8], n, out);
      matrix_ft_ij (0, 1, ex, ey, ez, d[1], d[3], d[5], d[7], d[9], n, out);
      matrix_ft_ij (1, 1, -ex, -ey, -ez, d[0], d[2], d[4], d[6], d[8], n, out);
      matrix_ft_ij (1, 0, -ex, -ey, -ez, d[1], d[3], d[5], d[7], d[9], n, out);
    }
}
