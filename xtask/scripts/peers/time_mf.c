/* Standalone timing of PyDy's generated C for the Whipple bicycle (no Python in the loop).
 *
 * Built by peers.py: gcc -O2 time_mf.c whipple_mf.c -lm, with whipple_mf.c/.h emitted by PyDy's
 * CMatrixGenerator (`void evaluate(q, u, r, p, M, F)`, M row-major NU x NU over the speeds in
 * KanesMethod's order) and state.h written by peers.py (NQ, NU, NR, NP and the state Q, U, R, P).
 * The generated code is a separate translation unit, so the compiler cannot hoist or drop calls.
 *
 * Prints one JSON object (`time_mf [repetitions]`): ns per call of M+F and of M+F followed by a
 * dense LU solve with partial pivoting, for every repetition, and M, F and the solved accelerations
 * at the state for checking, with the error of the solve of a system whose solution is known. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "state.h"
#include "whipple_mf.h"

#define REPETITIONS 21 /* unless the first argument says how many */
#define TARGET_NS 2.0e7 /* about 20 ms per repetition */

static int repetitions = REPETITIONS;

static double mass[NU * NU], forcing[NU];
static volatile double sink;

static double now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return 1e9 * (double)t.tv_sec + (double)t.tv_nsec;
}

/* Solve a x = b for one right-hand side: LU factorisation with partial pivoting of the row-major n x n
 * matrix a in place, the same row operations applied to b, then back substitution; x overwrites b.
 * Returns -1 on an exactly zero pivot. */
static int lu_solve(int n, double *a, double *b) {
    for (int k = 0; k < n; k++) {
        int pivot = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(a[i * n + k]) > fabs(a[pivot * n + k])) pivot = i;
        if (a[pivot * n + k] == 0.0) return -1;
        if (pivot != k) {
            for (int j = 0; j < n; j++) {
                double t = a[k * n + j];
                a[k * n + j] = a[pivot * n + j];
                a[pivot * n + j] = t;
            }
            double t = b[k];
            b[k] = b[pivot];
            b[pivot] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double l = a[i * n + k] / a[k * n + k];
            for (int j = k + 1; j < n; j++) a[i * n + j] -= l * a[k * n + j];
            b[i] -= l * b[k];
        }
    }
    for (int i = n - 1; i >= 0; i--) {
        double s = b[i];
        for (int j = i + 1; j < n; j++) s -= a[i * n + j] * b[j];
        b[i] = s / a[i * n + i];
    }
    return 0;
}

static void mf(long calls) {
    for (long i = 0; i < calls; i++) {
        evaluate(Q, U, R, P, mass, forcing);
        sink += mass[0] + forcing[0];
    }
}

static void mf_lu(long calls) {
    for (long i = 0; i < calls; i++) {
        evaluate(Q, U, R, P, mass, forcing);
        sink += lu_solve(NU, mass, forcing) + forcing[0];
    }
}

/* Calibrate the calls per repetition to about TARGET_NS, then time `repetitions` repetitions. */
static void time_it(const char *name, void (*f)(long)) {
    long calls = 1000;
    double t0 = now_ns();
    f(calls);
    double once = (now_ns() - t0) / (double)calls;
    calls = (long)(TARGET_NS / (once > 1.0 ? once : 1.0));
    if (calls < 1000) calls = 1000;
    printf("  \"%s\": {\"calls_per_repetition\": %ld, \"ns_per_call\": [", name, calls);
    for (int r = 0; r < repetitions; r++) {
        t0 = now_ns();
        f(calls);
        printf("%s%.3f", r ? ", " : "", (now_ns() - t0) / (double)calls);
    }
    printf("]},\n");
}

static void print_array(const char *name, const double *x, int n, const char *end) {
    printf("  \"%s\": [", name);
    for (int i = 0; i < n; i++) printf("%s%.17g", i ? ", " : "", x[i]);
    printf("]%s\n", end);
}

int main(int argc, char **argv) {
    if (argc > 1 && atoi(argv[1]) > 0) repetitions = atoi(argv[1]);
    printf("{\n");
    time_it("mf", mf);
    time_it("mf_lu", mf_lu);
    evaluate(Q, U, R, P, mass, forcing);
    print_array("M", mass, NU * NU, ",");
    print_array("F", forcing, NU, ",");
    /* The solve of M x = M [1 2 .. NU]^T, a check of lu_solve where u' = 0 makes the first trivial. */
    double known[NU], rhs[NU], m_copy[NU * NU];
    for (int i = 0; i < NU; i++) {
        rhs[i] = 0.0;
        for (int j = 0; j < NU; j++) rhs[i] += mass[i * NU + j] * (double)(j + 1);
    }
    for (int i = 0; i < NU * NU; i++) m_copy[i] = mass[i];
    int status = lu_solve(NU, mass, forcing) | lu_solve(NU, m_copy, rhs);
    double error = 0.0;
    for (int i = 0; i < NU; i++) {
        known[i] = fabs(rhs[i] - (double)(i + 1));
        if (known[i] > error) error = known[i];
    }
    printf("  \"lu_status\": %d,\n", status);
    printf("  \"lu_known_solution_error\": %.3e,\n", error);
    print_array("udot", forcing, NU, "");
    printf("}\n");
    return 0;
}
