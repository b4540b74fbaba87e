/* test_effort.c — load measures against closed forms of simple signals. */
#include "testutil.h"

#include "effort.h"

#define N 20001

static double t[N], qd[N], mu[N], st[N], stn[N];

/* A constant load f over T seconds: D = T / ET(f) exactly. */
static void test_constant_load(void **state)
{
    const effort_et *e = effort_et_for("knee");
    const double T = 30, f = 0.4, S = 150;
    effort_joint out;
    int i;
    (void)state;
    for (i = 0; i < N; i++) {
        t[i] = T * i / (N - 1);
        qd[i] = 0;
        mu[i] = -f * S;
        st[i] = S;
        stn[i] = -S;
    }
    effort_compute(t, N, qd, mu, 1, stn, st, 1, e, &out);
    assert_true(out.has_strength);
    assert_close(out.endurance, T / (19.38 * pow(f, -1.88)), 1e-12);
    assert_close(out.peak_pct, 40, 1e-12);
    assert_close(out.above_half_s, 0, 0);
    assert_close(out.impulse, f * S * T, 1e-9);
    assert_close(out.rms, f * S, 1e-9);
    assert_close(out.work_pos, 0, 0);
    assert_close(out.work_neg, 0, 0);
    /* at 0.9 of strength for 30 s the knee is past its endurance time */
    for (i = 0; i < N; i++)
        mu[i] = 0.9 * S;
    effort_compute(t, N, qd, mu, 1, stn, st, 1, e, &out);
    assert_close(out.endurance, T / effort_endurance_time(e, 0.9), 1e-12);
    assert_true(out.endurance >= 1 && out.endurance_flag);
    assert_close(out.above_half_s, T, 1e-9);
}

/* muscle = M sin(wt), qd = W cos(wt), strength S, over one period:
 * work +MW/w and -MW/w, impulse 4M/w, RMS M/sqrt 2, time above S/2:
 * T (1 - (2/pi) asin(S/(2M))). */
static void test_sinusoid(void **state)
{
    const double M = 40, W = 0.7, w = 2 * M_PI / 5, T = 5, S = 60;
    const effort_et *e = effort_et_for("shoulder");
    effort_joint out;
    int i;
    (void)state;
    for (i = 0; i < N; i++) {
        t[i] = T * i / (N - 1);
        mu[i] = M * sin(w * t[i]);
        qd[i] = W * cos(w * t[i]);
        st[i] = S;
        stn[i] = -S;
    }
    effort_compute(t, N, qd, mu, 1, stn, st, 1, e, &out);
    assert_close(out.work_pos, M * W / w, 1e-5);
    assert_close(out.work_neg, -M * W / w, 1e-5);
    assert_close(out.impulse, 4 * M / w, 1e-5);
    assert_close(out.rms, M / sqrt(2), 1e-5);
    assert_close(out.above_half_s, T * (1 - 2 / M_PI * asin(S / (2 * M))), 2 * T / (N - 1));
    assert_close(out.peak_pct, 100 * M / S, 1e-6);
    assert_false(out.endurance_flag);
}

/* Strided input (one joint of a row-major [n*nq] array) and no strength. */
static void test_stride_and_no_strength(void **state)
{
    static double tt[5], a[5 * 3], b[5 * 3];
    const effort_et *e = effort_et_for("wrist");
    effort_joint out;
    int i;
    (void)state;
    assert_string_equal(e->region, "general");
    assert_string_equal(effort_et_for("hip")->region, "trunk");
    for (i = 0; i < 5; i++) {
        tt[i] = i * 0.5;
        a[i * 3 + 1] = 2.0;     /* qd of joint 1 */
        b[i * 3 + 1] = 3.0;     /* muscle of joint 1 */
        a[i * 3] = b[i * 3] = 99; /* other joints: must not be read */
    }
    effort_compute(tt, 5, a + 1, b + 1, 3, NULL, NULL, 3, e, &out);
    assert_close(out.work_pos, 3.0 * 2.0 * 2.0, 1e-12);
    assert_false(out.has_strength);
    assert_true(isnan(out.endurance));
    assert_true(isnan(out.peak_pct));
}

/* effort_add_samples over blocks of uneven sizes, strided and with a
 * constant band (sstride 0), gives the measures of effort_add called
 * sample by sample, to the bit: zero torque, zero strength, a band that
 * turns NaN part way (the joint then has no strength data), a hold (the
 * same fraction over many samples). */
static void test_samples_in_blocks(void **state)
{
    static double tt[N], a[2 * N], b[2 * N], lo[2 * N], hi[2 * N];
    const double band[2] = {-20.0, 30.0};
    const int blocks[] = {1, 2, 511, 512, 513, 1000};
    const effort_et *e = effort_et_for("elbow");
    int pass, i, k;
    (void)state;
    for (i = 0; i < N; i++) {
        tt[i] = 0.001 * i;
        a[2 * i] = 1.5 * cos(0.01 * i);
        b[2 * i] = i % 97 == 0 ? 0.0 : i >= 3000 && i < 3400 ? 12.5 : 25.0 * sin(0.003 * i);
        hi[2 * i] = i == N - 300 ? NAN : i % 89 == 5 ? 0.0 : 28.0 + sin(0.02 * i);
        lo[2 * i] = i == N - 300 ? NAN : -22.0 - cos(0.02 * i);
    }
    for (pass = 0; pass < 3; pass++) {
        effort_acc one, blk;
        effort_joint ro, rb;
        const double *l = pass == 0 ? lo : pass == 1 ? &band[0] : NULL;
        const double *h = pass == 0 ? hi : pass == 1 ? &band[1] : NULL;
        int ss = pass == 0 ? 2 : 0;
        effort_begin(&one, e, l != NULL);
        effort_begin(&blk, e, l != NULL);
        for (i = 0; i < N; i++)
            effort_add(&one, tt[i], a[2 * i], b[2 * i], l ? l[(long)i * ss] : NAN,
                       h ? h[(long)i * ss] : NAN);
        for (i = 0, k = 0; i < N; k++) {
            int len = blocks[k % 6] < N - i ? blocks[k % 6] : N - i;
            effort_add_samples(&blk, tt + i, len, a + 2 * i, b + 2 * i, 2,
                               l ? l + (long)i * ss : NULL, h ? h + (long)i * ss : NULL, ss);
            i += len;
        }
        effort_end(&one, &ro);
        effort_end(&blk, &rb);
        assert_true(ro.work_pos == rb.work_pos && ro.work_neg == rb.work_neg);
        assert_true(ro.impulse == rb.impulse && ro.rms == rb.rms);
        assert_int_equal(ro.has_strength, rb.has_strength);
        assert_int_equal(ro.has_strength, pass == 1);
        assert_int_equal(ro.endurance_flag, rb.endurance_flag);
        if (pass == 1)
            assert_true(ro.peak_pct == rb.peak_pct && ro.above_half_s == rb.above_half_s &&
                        ro.endurance == rb.endurance && ro.endurance > 0.0);
        else
            assert_true(isnan(rb.peak_pct) && isnan(rb.endurance));
        assert_true(ro.work_pos > 0.0 && ro.work_neg < 0.0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_constant_load),
        cmocka_unit_test(test_sinusoid),
        cmocka_unit_test(test_stride_and_no_strength),
        cmocka_unit_test(test_samples_in_blocks),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
