/* irid: film.h -- reflectance and transmittance of a multilayer thin-film
 * stack: the seed-and-recurrence of Hirayama et al. 2000, eqs. 1-4, for s and
 * p polarisation, on lanes of wavelengths.  Shared by kernels (float) and the
 * host reference (double).  Conventions (docs/physics.md):
 *
 *   media 0 (ambient, lossless) .. N+1 (substrate); films 1..N;
 *   N_j = n_j + i k_j, k_j >= 0 absorbing; time dependence exp(-i w t);
 *   s = n_0 sin(theta_0), the conserved transverse component;
 *   q_j = n_j cos(theta_j) = sqrt(N_j^2 - s^2) with Im q_j >= 0 (and Re q_j >= 0
 *   where Im q_j = 0), so |exp(i phi_j)| <= 1 and nothing grows: thick
 *   absorbing layers and evanescent (TIR) layers underflow towards 0 instead
 *   of overflowing;
 *   phi_j = (2 pi / lambda) q_j d_j;
 *   boundary b lies between media b-1 (above) and b (below).
 *
 * Fresnel coefficients (the convention of Byrnes' tmm), written with N^2 only:
 *   r_s = (q_a - q_b) / (q_a + q_b)            t_s = 2 q_a / (q_a + q_b)
 *   r_p = (N_b^2 q_a - N_a^2 q_b) / D          t'_p = 2 N_b^2 q_a / D,
 *   D = N_b^2 q_a + N_a^2 q_b.
 * tmm's t_p = 2 N_a cos_a / (N_b cos_a + N_a cos_b) equals (N_a / N_b) t'_p;
 * over the stack those factors telescope to N_0 / N_sub, folded into T_p.
 *
 * Recurrence, bottom-up (eqs. 1-4):
 *   gamma = r_{N+1}, tau = t_{N+1};
 *   for b = N..1, with e = exp(i phi_b):
 *     gamma <- (r_b + gamma e^2) / (1 + r_b gamma e^2)
 *     tau   <- t_b tau e / (1 + r_b gamma e^2)
 * Power:  R = |gamma|^2;
 *   T_s = |tau_s|^2 Re(q_sub) / q_0;
 *   T_p = |tau'_p|^2 n_0^2 Re(N_sub^2 conj(q_sub)) / (|N_sub^2|^2 q_0),
 * the latter being |tau_p|^2 Re(N_sub conj(cos_sub)) / Re(N_0 conj(cos_0)).
 *
 * Usage, streaming from the substrate up (so callers can modulate each layer
 * as they go and nothing is stored per layer):
 *   irid_film_state st;
 *   irid_film_begin(&st, A_sub, n_0, q_0, lambda);  (q_0 = n_0 cos theta_0)
 *   for m = N..0: irid_film_push(&st, A_m, d_m);
 *   out = irid_film_finish(&st, lossless);
 *
 * where A = N^2 - n_0^2 is each medium's index excess over the ambient, which
 * the caller forms in double on the host (one rounding instead of rounding n,
 * then squaring, then subtracting).  Grazing incidence: N^2 - s^2 is formed
 * as A + q_0^2, with q_0 given by the caller from cos theta_0.  Forming n_0^2 (1 - sin^2 theta_0)
 * instead loses every digit of q_0 near 90 degrees in float (at 89.85
 * degrees, 1 - sin^2 keeps 2 significant digits). The ambient's own q is q_0
 * exactly.
 * or, where the Fresnel coefficients are precomputed (a non-dispersive stack),
 * irid_film_fresnel + irid_film_step.
 *
 * Specialisation: IRID_FILM_TRANSMIT=0 drops everything that only serves T.
 */
#ifndef IRID_FILM_H
#define IRID_FILM_H

#include "cplx.h"

#ifndef IRID_FILM_TRANSMIT
#define IRID_FILM_TRANSMIT 1
#endif
/* rescale the projective pair every this many boundaries (see
 * irid_film_step1) */
#ifndef IRID_FILM_RENORM
#define IRID_FILM_RENORM 4
#endif

typedef struct irid_fresnel {
    cplx rs, ts, rp, tp; /* tp is t'_p of the header comment */
} irid_fresnel;

typedef struct irid_film_state {
    cplx ns, ds;       /* gamma_s = ns / ds (projective, see irid_film_step1) */
    cplx np, dp;       /* gamma_p = np / dp */
    cplx ts, tp;       /* tau_s = ts / ds and tau'_p = tp / dp */
    cplx q_below;      /* q of the medium below the next boundary */
    cplx n2_below;     /* N^2 of that medium */
    cplx e_below;      /* exp(i phi) of that medium (unused for the substrate) */
    cplx q_sub, n2_sub;
    rvec n0, q0;       /* the ambient's index and n0 cos theta0 */
    rvec n02, q02;     /* their squares */
    rvec lam, inv_lam; /* the lanes' wavelengths and their reciprocals */
    int nboundaries;   /* boundaries folded in so far */
} irid_film_state;

typedef struct irid_film_rt {
    rvec Rs, Rp, Ts, Tp;
} irid_film_rt;

/* 1/z as conj(z)/|z|^2: one division.  For the film's own quantities only,
 * whose magnitudes lie within [1e-18, 1e18] for any physical stack (indices
 * and q below 1e3), so |z|^2 neither overflows nor underflows; cplx_div in
 * cplx.h is the general, overflow-safe division. */
IRID_FN cplx irid_film_recip(cplx z)
{
    rvec s = RV(1) / cplx_abs2(z);
    return cplx_make(z.re * s, -z.im * s);
}

/* q = sqrt(N^2 - s^2) = sqrt(A + q0^2) on the branch Im q >= 0, where
 * A = N^2 - n0^2, for passive media (Im A = 2nk >= 0, so the principal root
 * is already on that branch): w = sqrt((|x| + |z|)/2), t = y/(2w), q = (w, t)
 * for x >= 0 and (t, w) for x < 0, as in cplx_sqrt but with |z| =
 * sqrt(x^2 + y^2) unscaled (|z| < 1e18 here; only an exact critical angle
 * brings |z| below 1e-19, where q = 0 is returned). */
IRID_FN cplx irid_film_q(cplx a, rvec q02)
{
    rvec x = a.re + q02, y = a.im;
    rvec w = sqrt(RV(0.5) * (fabs(x) + sqrt(x * x + y * y)));
    rvec t = IRID_SEL(w > RV(0), y / (RV(2) * w), RV(0));
    ivec neg = x < RV(0);
    return cplx_make(IRID_SEL(neg, t, w), IRID_SEL(neg, w, t));
}

/* cos(2 pi f) and sin(2 pi f) for f in [-1/2, 1/2] cycles: quadrant k =
 * rint(4 f), remainder r = f - k/4 in [-1/8, 1/8] (exact), Taylor polynomials
 * in r with the powers of 2 pi folded into the coefficients (truncation
 * below 2e-9), then a rotation by k quarter turns.  About 1 ulp, no range
 * reduction, and the same on every device (library sin/cos differ by a few
 * ulp between devices, which high-finesse stacks amplify). */
IRID_FN void irid_sincos_cycles(rvec f, rvec *c, rvec *s)
{
#if defined(IRID_HOST) && !defined(IRID_HOST_FLOAT)
    /* the double reference: the library, correctly rounded to double */
    *c = cos(RV(6.283185307179586476925) * f);
    *s = sin(RV(6.283185307179586476925) * f);
#else
    rvec k = rint(RV(4) * f);
    rvec r = f - RV(0.25) * k;
    rvec r2 = r * r;
    rvec ps = r * (RV(6.2831853071795862) + r2 * (RV(-41.341702240399755) + r2 * (RV(81.605249276075043) + r2 * (RV(-76.705859753061361) + r2 * RV(42.058693944897634)))));
    rvec pc = RV(1) + r2 * (RV(-19.739208802178716) + r2 * (RV(64.939394022668282) + r2 * (RV(-85.456817206693714) + r2 * (RV(60.244641371876639) + r2 * RV(-26.426256783374388)))));
    /* k in {-2, -1, 0, 1, 2}: rotate (pc, ps) by k * 90 degrees */
    ivec odd = fabs(k) == RV(1);
    ivec neg_c = fabs(k) > RV(0.5);   /* k = +-1: c = -+ps; k = +-2: c = -pc */
    rvec cc = IRID_SEL(odd, ps, pc);
    rvec ss = IRID_SEL(odd, pc, ps);
    rvec sk = IRID_SEL(k < RV(0), RV(-1), RV(1));
    /* k = 1: (c, s) = (-ps, pc); k = -1: (ps, -pc); k = +-2: (-pc, -ps) */
    *c = IRID_SEL(odd, -sk * cc, IRID_SEL(neg_c, -cc, cc));
    *s = IRID_SEL(odd, sk * ss, IRID_SEL(neg_c, -ss, ss));
#endif
}

/* exp(i phi), phi = 2 pi q d / lambda, from qd = q.re d given as an exact
 * sum hi + lo, qim_d = q.im d, and 1/lambda.  The oscillating part is
 * computed in cycles with error-free products (fma) and reduced to [-1/2, 1/2]
 * cycles before any rounding of 2 pi enters: a float phase of 30 rad formed
 * directly carries about 1e-6 rad of rounding error per layer, which
 * high-finesse stacks amplify past 2e-5 in R (seen on the tmm golden rows).
 * Phases beyond 2^22 cycles have no fractional part in float and count as
 * whole cycles.  `decays` = 0 skips the exponential (q.im = 0 in every lane,
 * which callers with a per-point q know). */
IRID_FN cplx irid_film_phase_parts(rvec qd_hi, rvec qd_lo, rvec qim_d, rvec lam, rvec inv_lam,
                                   int decays)
{
    rvec c = qd_hi * inv_lam;
    rvec e2 = fma(-c, lam, qd_hi);    /* qd_hi - c lam exactly */
    rvec whole = rint(c);
    rvec frac = fma(e2 + qd_lo, inv_lam, c - whole);
    frac = IRID_SEL(fabs(c) < RV(4194304.0), frac, RV(0));
    rvec cs, sn;
    irid_sincos_cycles(frac, &cs, &sn);
    /* |(cs, sn)| = 1 to the last bit (one Newton step of 1/sqrt near 1): a
     * lossless layer must neither absorb nor amplify, or R + T = 1 and R = 1
     * under total internal reflection drift by many ulps over a stack. */
    rvec m = RV(1.5) - RV(0.5) * (cs * cs + sn * sn);
    if (decays)
        m = m * exp(RV(-6.283185307179586476925) * qim_d * inv_lam);
    return cplx_make(m * cs, m * sn);
}

IRID_FN cplx irid_film_phase(cplx q, rvec d, rvec lam, rvec inv_lam)
{
    rvec p = q.re * d;
    rvec e1 = fma(q.re, d, -p); /* q.re d = p + e1 exactly */
    return irid_film_phase_parts(p, e1, q.im * d, lam, inv_lam, 1);
}

/* Fresnel coefficients of the boundary from medium a (above) to b (below). */
IRID_FN irid_fresnel irid_film_fresnel(cplx n2a, cplx qa, cplx n2b, cplx qb)
{
    irid_fresnel f;
    cplx inv_s = irid_film_recip(cplx_add(qa, qb));
    f.rs = cplx_mul(cplx_sub(qa, qb), inv_s);
    cplx bqa = cplx_mul(n2b, qa);
    cplx aqb = cplx_mul(n2a, qb);
    cplx inv_p = irid_film_recip(cplx_add(bqa, aqb));
    f.rp = cplx_mul(cplx_sub(bqa, aqb), inv_p);
#if IRID_FILM_TRANSMIT
    f.ts = cplx_scale(cplx_mul(qa, inv_s), RV(2));
    f.tp = cplx_scale(cplx_mul(bqa, inv_p), RV(2));
#else
    f.ts = f.tp = cplx_real(RV(0));
#endif
    return f;
}

/* One step of eqs. 3-4 for one polarisation, in projective form: gamma is
 * carried as a pair (N, D) with gamma = N / D, and tau as T with tau = T / D.
 * With e = exp(i phi), E = e^2:
 *   (N, D) <- (r D + N E, D + r N E) s,   T <- T t e s,
 * where s rescales the pair to unit size.  Nothing is divided by the
 * recurrence's denominator 1 + r gamma E, which evanescent layers drive close
 * to 0 (|gamma| > 2000 inside a frustrated guide was seen): as a quotient
 * that loses 11 bits in float; as a pair the result stays accurate to a few
 * ulps in the projective sense, and R = |N|^2 / |D|^2 is formed once at the
 * top.  Any positive s works (it cancels in N / D and T / D), so it need not
 * be exact, nor be applied at every step: one step grows the pair by at most
 * (1 + |r|)(1 + |E|) <= 4, and shrinks it much only where |gamma| is already
 * large (by about 1/|gamma|), so rescaling every IRID_FILM_RENORM = 4 steps
 * keeps it far from float overflow and underflow. */
IRID_FN void irid_film_step1(cplx r, cplx t, cplx e, cplx e2, cplx *n, cplx *d, cplx *tau,
                             int renorm)
{
    cplx ne = cplx_mul(*n, e2);
    cplx n1 = cplx_add(cplx_mul(r, *d), ne);
    cplx d1 = cplx_add(*d, cplx_mul(r, ne));
    rvec sc = RV(1);
    if (renorm) {
        rvec m = fmax(fmax(fabs(n1.re), fabs(n1.im)), fmax(fabs(d1.re), fabs(d1.im)));
        sc = IRID_RECIP(fmax(m, RV(1e-30)));
        n1 = cplx_scale(n1, sc);
        d1 = cplx_scale(d1, sc);
    }
    *n = n1;
    *d = d1;
#if IRID_FILM_TRANSMIT
    *tau = cplx_scale(cplx_mul(*tau, cplx_mul(t, e)), sc);
#else
    (void)t;
    (void)tau;
    (void)e;
#endif
}

/* The same step when r and t are real (a boundary between two lossless
 * propagating media, the common case): a third of the multiplications. */
IRID_FN void irid_film_step1_real(rvec r, rvec t, cplx e, cplx e2, cplx *n, cplx *d, cplx *tau,
                                  int renorm)
{
    cplx ne = cplx_mul(*n, e2);
    cplx n1 = cplx_add(cplx_scale(*d, r), ne);
    cplx d1 = cplx_add(*d, cplx_scale(ne, r));
    rvec sc = RV(1);
    if (renorm) {
        rvec m = fmax(fmax(fabs(n1.re), fabs(n1.im)), fmax(fabs(d1.re), fabs(d1.im)));
        sc = IRID_RECIP(fmax(m, RV(1e-30)));
        n1 = cplx_scale(n1, sc);
        d1 = cplx_scale(d1, sc);
    }
    *n = n1;
    *d = d1;
#if IRID_FILM_TRANSMIT
    *tau = cplx_scale(cplx_mul(*tau, e), t * sc);
#else
    (void)t;
    (void)tau;
    (void)e;
#endif
}

/* Fold in boundary f.  `first` marks the lowest boundary (the seed, eqs.
 * 1-2: gamma = r, tau = t), where e is not used. */
IRID_FN void irid_film_step(irid_film_state *st, irid_fresnel f, cplx e, int first)
{
    if (first) {
        st->ns = f.rs;
        st->np = f.rp;
        st->ds = st->dp = cplx_real(RV(1));
        st->ts = f.ts;
        st->tp = f.tp;
    } else {
        cplx e2 = cplx_mul(e, e);
        int rn = (st->nboundaries % IRID_FILM_RENORM) == 0;
        irid_film_step1(f.rs, f.ts, e, e2, &st->ns, &st->ds, &st->ts, rn);
        irid_film_step1(f.rp, f.tp, e, e2, &st->np, &st->dp, &st->tp, rn);
    }
    st->nboundaries++;
}

/* irid_film_step for a boundary whose r and t are real (see above). */
IRID_FN void irid_film_step_real(irid_film_state *st, rvec rs, rvec ts, rvec rp, rvec tp, cplx e)
{
    cplx e2 = cplx_mul(e, e);
    int rn = (st->nboundaries % IRID_FILM_RENORM) == 0;
    irid_film_step1_real(rs, ts, e, e2, &st->ns, &st->ds, &st->ts, rn);
    irid_film_step1_real(rp, tp, e, e2, &st->np, &st->dp, &st->tp, rn);
    st->nboundaries++;
}

IRID_FN void irid_film_begin(irid_film_state *st, cplx a_sub, rvec n0, rvec q0, rvec lam)
{
    st->lam = lam;
    st->inv_lam = RV(1) / lam;
    cplx n2_sub = cplx_make(a_sub.re + n0 * n0, a_sub.im);
    st->n0 = n0;
    st->q0 = q0;
    st->n02 = n0 * n0;
    st->q02 = q0 * q0;
    st->q_sub = st->q_below = irid_film_q(a_sub, st->q02);
    st->n2_sub = st->n2_below = n2_sub;
    st->e_below = cplx_real(RV(1));
    st->ns = st->np = st->ts = st->tp = cplx_real(RV(0));
    st->ds = st->dp = cplx_real(RV(1));
    st->nboundaries = 0;
}

/* Put medium m (index excess a = N^2 - n0^2, thickness d, in the units of
 * lambda) on top of everything pushed so far. */
IRID_FN void irid_film_push(irid_film_state *st, cplx a, rvec d)
{
    cplx q = irid_film_q(a, st->q02);
    cplx n2 = cplx_make(a.re + st->n02, a.im);
    irid_film_step(st, irid_film_fresnel(n2, q, st->n2_below, st->q_below), st->e_below,
                   st->nboundaries == 0);
    st->q_below = q;
    st->n2_below = n2;
    st->e_below = irid_film_phase(q, d, st->lam, st->inv_lam);
}

/* What irid_film_push computes for a medium over the one below it: its q,
 * N^2 and phase factor and the boundary's Fresnel coefficients. */
typedef struct irid_film_push_cache {
    irid_fresnel f;
    cplx q, n2, e;
    int real; /* r and t real in every lane: both media lossless and propagating */
} irid_film_push_cache;

/* irid_film_push, keeping what it computed in *c.  With `reuse`, *c already
 * holds them: the medium and the one below it are the same (material,
 * thickness, modulation) as two pushes before, as in a periodic stack
 * (nacre's 14 aragonite-conchiolin pairs), so only the recurrence's step
 * remains.  A boundary whose r and t are real in every lane takes the real
 * step (irid_film_step_real), a third of the multiplications. */
IRID_FN void irid_film_push_keep(irid_film_state *st, cplx a, rvec d, irid_film_push_cache *c, int reuse)
{
    if (!reuse) {
        c->q = irid_film_q(a, st->q02);
        c->n2 = cplx_make(a.re + st->n02, a.im);
        c->f = irid_film_fresnel(c->n2, c->q, st->n2_below, st->q_below);
        c->e = irid_film_phase(c->q, d, st->lam, st->inv_lam);
        c->real = IRID_ALL_ZERO(c->f.rs.im) && IRID_ALL_ZERO(c->f.rp.im) && IRID_ALL_ZERO(c->f.ts.im) &&
                  IRID_ALL_ZERO(c->f.tp.im);
    }
    if (c->real && st->nboundaries > 0)
        irid_film_step_real(st, c->f.rs.re, c->f.ts.re, c->f.rp.re, c->f.tp.re, st->e_below);
    else
        irid_film_step(st, c->f, st->e_below, st->nboundaries == 0);
    st->q_below = c->q;
    st->n2_below = c->n2;
    st->e_below = c->e;
}

/* Power reflectance and transmittance (q0 > 0).
 * `lossless` (every medium has k = 0) enables energy conservation, R + T = 1:
 * the smaller of R and T is kept from the recurrence and the other is 1
 * minus it.  Under total internal reflection T = 0 exactly (Re q_sub = 0), so
 * R = 1 exactly; without this, evanescent layers inside the stack make the
 * recurrence's |gamma| drift by up to ~4e-5 in float (tmm golden rows). */
IRID_FN irid_film_rt irid_film_finish(const irid_film_state *st, int lossless)
{
    rvec n0 = st->n0, q0 = st->q0;
    irid_film_rt o;
    rvec ids = RV(1) / cplx_abs2(st->ds), idp = RV(1) / cplx_abs2(st->dp);
    o.Rs = cplx_abs2(st->ns) * ids;
    o.Rp = cplx_abs2(st->np) * idp;
#if IRID_FILM_TRANSMIT
    cplx ns2 = st->n2_sub;
    rvec inv_q0 = RV(1) / q0;
    o.Ts = cplx_abs2(st->ts) * ids * st->q_sub.re * inv_q0;
    /* Re(N^2 conj q) = N2.re q.re + N2.im q.im */
    rvec num = ns2.re * st->q_sub.re + ns2.im * st->q_sub.im;
    rvec a2 = cplx_abs2(ns2); /* |N_sub^2|^2; overflows only for |N_sub| > 1e9 */
    o.Tp = cplx_abs2(st->tp) * idp * n0 * n0 * num / a2 * inv_q0;
    if (lossless) {
        ivec ks = o.Rs <= o.Ts, kp = o.Rp <= o.Tp;
        rvec rs = IRID_SEL(ks, o.Rs, RV(1) - o.Ts), ts = IRID_SEL(ks, RV(1) - o.Rs, o.Ts);
        rvec rp = IRID_SEL(kp, o.Rp, RV(1) - o.Tp), tp = IRID_SEL(kp, RV(1) - o.Rp, o.Tp);
        o.Rs = rs;
        o.Ts = ts;
        o.Rp = rp;
        o.Tp = tp;
    }
#else
    (void)lossless;
    o.Ts = o.Tp = RV(0);
#endif
    return o;
}

#endif /* IRID_FILM_H */
