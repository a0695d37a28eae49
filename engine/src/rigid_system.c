#include "rigid_system.h"
#include "arena.h"

#include <math.h>
#include <string.h>

size_t rigid_system_bytes(const pt_model *m)
{
    size_t n = 6 * (size_t)m->nfree;
    return sizeof(double) * (n * n + 2 * n) + 3 * 64;
}

static pt_mat3 world_inertia(const pt_model *m, const pt_data *d, int b)
{
    pt_mat3 r = ptu_q_to_m3(ptu_q_load(&d->body_quat[4 * b]));
    const double *I = &m->body_inertia[3 * b];
    return ptu_m3_mul(ptu_m3_mul(r, ptu_m3_diag(I[0], I[1], I[2])), ptu_m3_transpose(r));
}

void rigid_system_begin(rigid_system *s, const pt_model *m, pt_data *d, double h)
{
    s->m = m;
    s->d = d;
    s->h = h;
    s->n = 6 * m->nfree;
    size_t n = (size_t)s->n;
    s->A = arena_take(d, sizeof(double) * n * n);
    s->rhs = arena_take(d, sizeof(double) * n);
    memset(s->A, 0, sizeof(double) * n * n);
    memset(s->rhs, 0, sizeof(double) * n);
    for (int b = 0; b < m->nbody; b++) {
        int f = m->body_free_index[b];
        if (f < 0) continue;
        double *A = s->A + (size_t)(6 * f) * n + 6 * f;
        for (int i = 0; i < 3; i++) A[(size_t)i * n + i] = m->body_mass[b];
        pt_mat3 I = world_inertia(m, d, b);
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) A[(size_t)(3 + i) * n + 3 + j] = I.m[3 * i + j];
    }
}

void rigid_system_wrench(rigid_system *s, int body, pt_vec3 force, pt_vec3 torque)
{
    ptu_v3_store(&s->d->body_force[3 * body], ptu_v3_add(ptu_v3_load(&s->d->body_force[3 * body]), force));
    ptu_v3_store(&s->d->body_torque[3 * body], ptu_v3_add(ptu_v3_load(&s->d->body_torque[3 * body]), torque));
    int f = s->m->body_free_index[body];
    if (f < 0) return;
    double *r = s->rhs + 6 * f;
    r[0] += s->h * force.x;
    r[1] += s->h * force.y;
    r[2] += s->h * force.z;
    r[3] += s->h * torque.x;
    r[4] += s->h * torque.y;
    r[5] += s->h * torque.z;
}

void rigid_system_force_at(rigid_system *s, int body, pt_vec3 point, pt_vec3 force)
{
    pt_vec3 r = ptu_v3_sub(point, ptu_v3_load(&s->d->body_pos[3 * body]));
    rigid_system_wrench(s, body, force, ptu_v3_cross(r, force));
}

/* 3x6 map from a body's (v, w) to the velocity of a point at offset r: [I, -[r]x]. */
static void point_jacobian(pt_vec3 r, double sign, double J[3][6])
{
    pt_mat3 S = ptu_m3_skew(r);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            J[i][j] = sign * (i == j);
            J[i][3 + j] = -sign * S.m[3 * i + j];
        }
}

static void angular_jacobian(double sign, double J[3][6])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 6; j++) J[i][j] = (j == 3 + i) ? sign : 0.0;
}

/* Adds Ji^T (h^2 K + h D) Jj to the (i, j) block and -h^2 Ji^T K Jj v_j to rhs_i. */
static void add_block(rigid_system *s, int bi, double Ji[3][6], int bj, double Jj[3][6], pt_mat3 K,
                      pt_mat3 D)
{
    int fi = s->m->body_free_index[bi], fj = s->m->body_free_index[bj];
    if (fi < 0 || fj < 0) return;
    double h = s->h, W[3][3];
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++) W[a][b] = h * h * K.m[3 * a + b] + h * D.m[3 * a + b];
    double WJ[3][6], KJv[3] = {0, 0, 0};
    const double *vj_lin = &s->d->body_vel[3 * bj], *vj_ang = &s->d->body_angvel[3 * bj];
    double vj[6] = {vj_lin[0], vj_lin[1], vj_lin[2], vj_ang[0], vj_ang[1], vj_ang[2]};
    double Jv[3];
    for (int a = 0; a < 3; a++) {
        Jv[a] = 0;
        for (int c = 0; c < 6; c++) Jv[a] += Jj[a][c] * vj[c];
    }
    for (int a = 0; a < 3; a++) {
        for (int c = 0; c < 6; c++) WJ[a][c] = W[a][0] * Jj[0][c] + W[a][1] * Jj[1][c] + W[a][2] * Jj[2][c];
        KJv[a] = K.m[3 * a] * Jv[0] + K.m[3 * a + 1] * Jv[1] + K.m[3 * a + 2] * Jv[2];
    }
    size_t n = (size_t)s->n;
    double *A = s->A + (size_t)(6 * fi) * n + 6 * fj;
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 6; c++)
            A[(size_t)r * n + c] += Ji[0][r] * WJ[0][c] + Ji[1][r] * WJ[1][c] + Ji[2][r] * WJ[2][c];
    double *rhs = s->rhs + 6 * fi;
    for (int r = 0; r < 6; r++)
        rhs[r] -= h * h * (Ji[0][r] * KJv[0] + Ji[1][r] * KJv[1] + Ji[2][r] * KJv[2]);
}

static void couple(rigid_system *s, int a, double Ja[3][6], int b, double Jb[3][6], pt_mat3 K, pt_mat3 D)
{
    int ua = a >= 0 && s->m->body_free_index[a] >= 0, ub = b >= 0 && s->m->body_free_index[b] >= 0;
    if (ua) add_block(s, a, Ja, a, Ja, K, D);
    if (ub) add_block(s, b, Jb, b, Jb, K, D);
    if (ua && ub) {
        add_block(s, a, Ja, b, Jb, K, D);
        add_block(s, b, Jb, a, Ja, K, D);
    }
}

void rigid_system_point_coupling(rigid_system *s, int a, pt_vec3 ra, int b, pt_vec3 rb, pt_mat3 K, pt_mat3 D)
{
    double Ja[3][6], Jb[3][6];
    point_jacobian(ra, -1.0, Ja);
    point_jacobian(rb, 1.0, Jb);
    couple(s, a, Ja, b, Jb, K, D);
}

void rigid_system_angular_coupling(rigid_system *s, int a, int b, pt_mat3 K, pt_mat3 D)
{
    double Ja[3][6], Jb[3][6];
    angular_jacobian(-1.0, Ja);
    angular_jacobian(1.0, Jb);
    couple(s, a, Ja, b, Jb, K, D);
}

void rigid_system_carried_mass(rigid_system *s, int body, pt_vec3 r, double mass)
{
    int f = s->m->body_free_index[body];
    if (f < 0) return;
    double J[3][6];
    point_jacobian(r, 1.0, J);
    size_t n = (size_t)s->n;
    double *A = s->A + (size_t)(6 * f) * n + 6 * f;
    for (int a = 0; a < 6; a++)
        for (int c = 0; c < 6; c++) A[(size_t)a * n + c] += mass * (J[0][a] * J[0][c] + J[1][a] * J[1][c] + J[2][a] * J[2][c]);
}

/* In-place Cholesky A = L L^T (lower triangle), then solves for x in rhs. */
static int cholesky_solve(double *A, double *x, int n)
{
    for (int j = 0; j < n; j++) {
        double dj = A[(size_t)j * n + j];
        for (int k = 0; k < j; k++) dj -= A[(size_t)j * n + k] * A[(size_t)j * n + k];
        if (!(dj > 0)) return -1;
        double ljj = sqrt(dj);
        A[(size_t)j * n + j] = ljj;
        for (int i = j + 1; i < n; i++) {
            double v = A[(size_t)i * n + j];
            for (int k = 0; k < j; k++) v -= A[(size_t)i * n + k] * A[(size_t)j * n + k];
            A[(size_t)i * n + j] = v / ljj;
        }
    }
    for (int i = 0; i < n; i++) {
        double v = x[i];
        for (int k = 0; k < i; k++) v -= A[(size_t)i * n + k] * x[k];
        x[i] = v / A[(size_t)i * n + i];
    }
    for (int i = n - 1; i >= 0; i--) {
        double v = x[i];
        for (int k = i + 1; k < n; k++) v -= A[(size_t)k * n + i] * x[k];
        x[i] = v / A[(size_t)i * n + i];
    }
    return 0;
}

int rigid_system_solve(rigid_system *s)
{
    const pt_model *m = s->m;
    pt_data *d = s->d;
    /* the symmetric system is factored from its lower triangle; averaging the two halves
       keeps round-off from the separate block sums out of it */
    size_t n = (size_t)s->n;
    for (size_t i = 0; i < n; i++)
        for (size_t j = 0; j < i; j++) {
            double v = 0.5 * (s->A[i * n + j] + s->A[j * n + i]);
            s->A[i * n + j] = v;
        }
    if (cholesky_solve(s->A, s->rhs, s->n) < 0) return -1;
    for (int b = 0; b < m->nbody; b++) {
        int f = m->body_free_index[b];
        if (f < 0) {
            memset(&d->body_vel[3 * b], 0, 3 * sizeof(double));
            memset(&d->body_angvel[3 * b], 0, 3 * sizeof(double));
            continue;
        }
        const double *dv = s->rhs + 6 * f;
        pt_vec3 v = ptu_v3_add(ptu_v3_load(&d->body_vel[3 * b]), ptu_v3(dv[0], dv[1], dv[2]));
        pt_vec3 w = ptu_v3_add(ptu_v3_load(&d->body_angvel[3 * b]), ptu_v3(dv[3], dv[4], dv[5]));
        ptu_v3_store(&d->body_vel[3 * b], v);
        ptu_v3_store(&d->body_angvel[3 * b], w);
        ptu_v3_store(&d->body_pos[3 * b], ptu_v3_madd(ptu_v3_load(&d->body_pos[3 * b]), v, s->h));
        ptu_q_store(&d->body_quat[4 * b], ptu_q_integrate(ptu_q_load(&d->body_quat[4 * b]), w, s->h));
    }
    return 0;
}
