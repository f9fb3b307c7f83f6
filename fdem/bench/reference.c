/* The reference loop of `fdem bench` (fdem/bench/reference.py compiles and calls it): the intact bench block's
 * whole step, written once in C for this one scene, as a hand-written code would: one loop over the triangles that
 * sets each node's force (elastic CST, finite rotations, St Venant-Kirchhoff; no viscosity, no pre-stress), one over
 * the joints that adds theirs straight into it (Munjiza's breakable joint law with its softening check, its damage
 * and its work, as fdem/kernels/joints.py), one over the nodes for the central-difference update, and the loop over
 * the steps inside. Every pointer is restrict: nothing aliases. Units as fdem's kernels: m, m/s, N/m, Pa, J/m. */
#include <math.h>
#include <stdint.h>

#define SOFT_A 0.63
#define SOFT_B 1.8
#define SOFT_C 6.0
/* columns of the per-material law table (fdem/kernels/joints.py, material_law) */
enum { LAW_PF, LAW_INV_PF, LAW_FT, LAW_HALF_INV_FT, LAW_C, LAW_HALF_INV_C, LAW_TANPHI, LAW_INV_DOPEN, LAW_INV_DSLIP };

static inline double softening_z(double D)
{
    const double a = SOFT_A, b = SOFT_B, c = SOFT_C;
    if (D >= 1.0) return 0.0;
    if (D <= 0.0) return 1.0;
    double r = 1.0 - D, r2 = r * r, r6 = r2 * r2 * r2;
    return (1.0 - (a + b - 1.0) / (a + b) * exp(D * (a + c * b) / ((a + b) * (1.0 - a - b)))) * (a * r + b * r6);
}

/* shear strength, peak slip and its reciprocal at opening o: compression raises the strength */
static inline void peak_slip(double o, double k_n, double c, double tanphi, double h_inv_pf, double sp_t,
                             double inv_sp_t, double *fs, double *sp, double *inv_sp)
{
    if (o < 0.0) {
        *fs = c - k_n * o * tanphi;
        *sp = 2.0 * *fs * h_inv_pf;
        *inv_sp = 0.5 * k_n / *fs;
    } else {
        *fs = c;
        *sp = sp_t;
        *inv_sp = inv_sp_t;
    }
}

static inline void traction(double o, double sl, double D, double k_n, double ft, double c, double tanphi,
                            double h_inv_pf, double inv_op, double sp_t, double inv_sp_t, double *sig, double *tau)
{
    double z = D > 0.0 ? softening_z(D) : 1.0;
    if (o < 0.0) {
        *sig = k_n * o;
    } else {
        double x = o * inv_op;
        *sig = x < 1.0 ? ft * (2.0 * x - x * x) * z : ft * z;
    }
    double fs, sp, inv_sp;
    peak_slip(o, k_n, c, tanphi, h_inv_pf, sp_t, inv_sp_t, &fs, &sp, &inv_sp);
    double y = fabs(sl) * inv_sp;
    double t = y < 1.0 ? fs * (2.0 * y - y * y) * z : fs * z;
    *tau = sl < 0.0 ? -t : t;
}

/* one end of a joint: its new opening, slip, damage, tractions and the work of the step */
static inline void joint_end(double dx, double dy, double tx, double ty, double inv_L, double L, double D_old,
                             double o_old, double s_old, double k_n, double ft, double c, double tanphi,
                             double h_inv_pf, double op, double inv_op, double sp_t, double inv_sp_t,
                             double inv_dopen, double inv_dslip, double *o_out, double *s_out, double *D_out,
                             double *sig, double *tau, double *dw)
{
    double o = (dx * ty - dy * tx) * inv_L;
    double sl = (dx * tx + dy * ty) * inv_L;
    double D = D_old;
    double fs, sp, inv_sp;
    peak_slip(o, k_n, c, tanphi, h_inv_pf, sp_t, inv_sp_t, &fs, &sp, &inv_sp);
    double d_o = o - op, d_s = fabs(sl) - sp;
    if (d_o > 0.0 || d_s > 0.0) {
        double ro = d_o > 0.0 ? d_o * inv_dopen : 0.0;
        double rs = d_s > 0.0 ? d_s * inv_dslip : 0.0;
        double d = sqrt(ro * ro + rs * rs);
        if (d > D) D = d < 1.0 ? d : 1.0;
    }
    double sig_old, tau_old;
    traction(o, sl, D, k_n, ft, c, tanphi, h_inv_pf, inv_op, sp_t, inv_sp_t, sig, tau);
    traction(o_old, s_old, D_old, k_n, ft, c, tanphi, h_inv_pf, inv_op, sp_t, inv_sp_t, &sig_old, &tau_old);
    *dw = 0.25 * L * ((*sig + sig_old) * (o - o_old) + (*tau + tau_old) * (sl - s_old));
    *o_out = o;
    *s_out = sl;
    *D_out = D;
}

/* Advance nsteps steps of dt. out[0] += the work of the held components' reactions, out[1] = the last step's sum
 * of squared speeds, out[2] += the joints that broke. Arrays are C-ordered: x, v, f, vfix (nn,2); fixed (nn,2)
 * bytes; tri (nt,3); Dinv0 (nt,2,2); stress (nt,3); jn (nj,4); dmg (nj,2); state (nj,2,2); law (nm,9). */
void reference_run(int64_t nsteps, double dt, int64_t nn, double *restrict x, double *restrict v,
                   double *restrict f, const double *restrict mass, const uint8_t *restrict fixed,
                   const double *restrict vfix, int64_t nt, const int64_t *restrict tri,
                   const double *restrict Dinv0, const double *restrict lam, const double *restrict mu,
                   double *restrict stress, int64_t nj, const int32_t *restrict jn, const double *restrict jh,
                   const int32_t *restrict jmat, const double *restrict law, double *restrict dmg,
                   double *restrict state, double *restrict work, double *restrict soft, double *restrict out)
{
    const double inv_dt = 1.0 / dt;
    for (int64_t step = 0; step < nsteps; step++) {
        for (int64_t t = 0; t < nt; t++) {
            int64_t i0 = tri[3 * t], i1 = tri[3 * t + 1], i2 = tri[3 * t + 2];
            double a00 = x[2 * i1] - x[2 * i0], a01 = x[2 * i2] - x[2 * i0];
            double a10 = x[2 * i1 + 1] - x[2 * i0 + 1], a11 = x[2 * i2 + 1] - x[2 * i0 + 1];
            const double *B = Dinv0 + 4 * t;
            double F00 = a00 * B[0] + a01 * B[2], F01 = a00 * B[1] + a01 * B[3];
            double F10 = a10 * B[0] + a11 * B[2], F11 = a10 * B[1] + a11 * B[3];
            double E00 = 0.5 * (F00 * F00 + F10 * F10 - 1.0), E11 = 0.5 * (F01 * F01 + F11 * F11 - 1.0);
            double E01 = 0.5 * (F00 * F01 + F10 * F11);
            double J = F00 * F11 - F01 * F10, tr = E00 + E11;
            double S00 = lam[t] * tr + 2.0 * mu[t] * E00, S11 = lam[t] * tr + 2.0 * mu[t] * E11;
            double S01 = 2.0 * mu[t] * E01;
            double FS00 = F00 * S00 + F01 * S01, FS01 = F00 * S01 + F01 * S11;
            double FS10 = F10 * S00 + F11 * S01, FS11 = F10 * S01 + F11 * S11;
            double s00 = (FS00 * F00 + FS01 * F01) / J, s11 = (FS10 * F10 + FS11 * F11) / J;
            double s01 = (FS00 * F10 + FS01 * F11) / J;
            stress[3 * t] = s00;
            stress[3 * t + 1] = s11;
            stress[3 * t + 2] = s01;
            double det = a00 * a11 - a01 * a10, area = 0.5 * det, inv = 1.0 / det;
            double g1x = a11 * inv, g1y = -a01 * inv, g2x = -a10 * inv, g2y = a00 * inv;
            double f1x = -area * (s00 * g1x + s01 * g1y), f1y = -area * (s01 * g1x + s11 * g1y);
            double f2x = -area * (s00 * g2x + s01 * g2y), f2y = -area * (s01 * g2x + s11 * g2y);
            f[2 * i1] = f1x;
            f[2 * i1 + 1] = f1y;
            f[2 * i2] = f2x;
            f[2 * i2 + 1] = f2y;
            f[2 * i0] = -(f1x + f2x);
            f[2 * i0 + 1] = -(f1y + f2y);
        }
        for (int64_t j = 0; j < nj; j++) {
            double D0_old = dmg[2 * j], D1_old = dmg[2 * j + 1];
            if (D0_old >= 1.0 && D1_old >= 1.0) continue;
            int64_t n0 = jn[4 * j], n1 = jn[4 * j + 1], m0 = jn[4 * j + 2], m1 = jn[4 * j + 3];
            double tx = 0.5 * (x[2 * n1] + x[2 * m1] - x[2 * n0] - x[2 * m0]);
            double ty = 0.5 * (x[2 * n1 + 1] + x[2 * m1 + 1] - x[2 * n0 + 1] - x[2 * m0 + 1]);
            double L = sqrt(tx * tx + ty * ty), inv_L = 1.0 / L;
            const double *lw = law + 9 * jmat[j];
            double h = jh[j], k_n = lw[LAW_PF] / h, ft = lw[LAW_FT], c = lw[LAW_C];
            double h_inv_pf = h * lw[LAW_INV_PF], op = 2.0 * ft * h_inv_pf, inv_op = k_n * lw[LAW_HALF_INV_FT];
            double sp_t = 2.0 * c * h_inv_pf, inv_sp_t = k_n * lw[LAW_HALF_INV_C];
            double *st = state + 4 * j;
            double o0, s0, D0, sig0, tau0, dw0, o1, s1, D1, sig1, tau1, dw1;
            joint_end(x[2 * m0] - x[2 * n0], x[2 * m0 + 1] - x[2 * n0 + 1], tx, ty, inv_L, L, D0_old, st[0], st[1],
                      k_n, ft, c, lw[LAW_TANPHI], h_inv_pf, op, inv_op, sp_t, inv_sp_t, lw[LAW_INV_DOPEN],
                      lw[LAW_INV_DSLIP], &o0, &s0, &D0, &sig0, &tau0, &dw0);
            joint_end(x[2 * m1] - x[2 * n1], x[2 * m1 + 1] - x[2 * n1 + 1], tx, ty, inv_L, L, D1_old, st[2], st[3],
                      k_n, ft, c, lw[LAW_TANPHI], h_inv_pf, op, inv_op, sp_t, inv_sp_t, lw[LAW_INV_DOPEN],
                      lw[LAW_INV_DSLIP], &o1, &s1, &D1, &sig1, &tau1, &dw1);
            work[j] += dw0 + dw1;
            double sw = (D0 > 0.0 ? dw0 : 0.0) + (D1 > 0.0 ? dw1 : 0.0);
            if (sw != 0.0) soft[j] += sw;
            dmg[2 * j] = D0;
            dmg[2 * j + 1] = D1;
            st[0] = o0;
            st[1] = s0;
            st[2] = o1;
            st[3] = s1;
            if (D0 >= 1.0 && D1 >= 1.0) {
                out[2] += 1.0;
                continue;
            }
            double fx0 = 0.5 * (sig0 * ty + tau0 * tx), fy0 = 0.5 * (tau0 * ty - sig0 * tx);
            double fx1 = 0.5 * (sig1 * ty + tau1 * tx), fy1 = 0.5 * (tau1 * ty - sig1 * tx);
            f[2 * n0] += fx0;
            f[2 * n0 + 1] += fy0;
            f[2 * m0] -= fx0;
            f[2 * m0 + 1] -= fy0;
            f[2 * n1] += fx1;
            f[2 * n1 + 1] += fy1;
            f[2 * m1] -= fx1;
            f[2 * m1 + 1] -= fy1;
        }
        double w = 0.0, speed2 = 0.0;
        for (int64_t i = 0; i < nn; i++) {
            double m = mass[i], inv_m = 1.0 / m;
            for (int d = 0; d < 2; d++) {
                double fi = f[2 * i + d], v_old = v[2 * i + d], v_new;
                if (fixed[2 * i + d]) {
                    v_new = vfix[2 * i + d];
                    w += (m * (v_new - v_old) * inv_dt - fi) * 0.5 * (v_old + v_new);
                } else {
                    v_new = v_old + dt * fi * inv_m;
                }
                v[2 * i + d] = v_new;
                x[2 * i + d] += dt * v_new;
                speed2 += v_new * v_new;
            }
        }
        out[0] += dt * w;
        out[1] = speed2;
    }
}
