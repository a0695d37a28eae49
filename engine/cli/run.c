/* partus run: step a scenario headless; write metrics.csv, the JSON reports and the plot.
 * Files are written under temporary names and renamed into place only when the run has
 * finished, so a failed run leaves nothing partial behind. */
#include "cli.h"
#include "plot.h"
#include "run_report.h"
#include "partus/partus.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

typedef struct {
    const char *scenario;
    const char *out;
    double duration;    /* < 0: the scenario's own */
    double sample_hz;
} run_options;

static int parse_options(int argc, char **argv, run_options *o)
{
    o->scenario = NULL;
    o->out = NULL;
    o->duration = -1;
    o->sample_hz = 100;
    for (int i = 1; i < argc; i++) {
        char *end;
        if (strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
            o->duration = strtod(argv[++i], &end);
            if (*end || !(o->duration > 0) || o->duration > 1e6) {
                fprintf(stderr, "partus run: --duration takes seconds, more than 0 and at most 1e6\n");
                return -1;
            }
        } else if (strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
            o->out = argv[++i];
        } else if (strcmp(argv[i], "--sample-hz") == 0 && i + 1 < argc) {
            o->sample_hz = strtod(argv[++i], &end);
            if (*end || !(o->sample_hz > 0) || o->sample_hz > 1e5) {
                fprintf(stderr, "partus run: --sample-hz takes a rate in Hz, more than 0 and at most 1e5\n");
                return -1;
            }
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "partus run: unknown option '%s'\n", argv[i]);
            return -1;
        } else if (!o->scenario) {
            o->scenario = argv[i];
        } else {
            fprintf(stderr, "partus run: one scenario at a time ('%s' is extra)\n", argv[i]);
            return -1;
        }
    }
    if (!o->scenario) {
        fprintf(stderr, "usage: partus run SCENARIO.json [--duration S] [--out DIR] [--sample-hz N]\n");
        return -1;
    }
    return 0;
}

static void csv_header(FILE *f, const pt_model *m)
{
    fprintf(f, "time_s");
    for (int b = 0; b < m->nbody; b++)
        fprintf(f, ",%1$s_x_m,%1$s_y_m,%1$s_z_m,%1$s_qx,%1$s_qy,%1$s_qz,%1$s_qw", m->body_name[b]);
    if (m->neck_bushing >= 0)
        fprintf(f, ",neck_flexion_deg,neck_axial_rotation_deg,neck_lateral_bending_deg,"
                   "neck_torque_bend_nm,neck_torque_twist_nm,neck_torque_lateral_nm,"
                   "neck_force_x_n,neck_force_y_n,neck_force_z_n,neck_stretch_m");
    if (m->has_labour) fprintf(f, ",leading_point_y_m,station_cm,rotation_deg,expulsion_force_n");
    for (int i = 0; i < pt_tissue_count(m); i++) {
        pt_tissue_info ti;
        pt_tissue_get(m, i, &ti);
        fprintf(f, ",%1$s_force_n,%1$s_max_stretch,%1$s_inverted_elements", ti.name);
    }
    for (int a = 0; a < m->nbody; a++)
        for (int b = 0; b < m->nbody; b++)
            if (pt_contact_pair_exists(m, a, b)) fprintf(f, ",contact_%s_%s_n", m->body_name[a], m->body_name[b]);
    fprintf(f, ",kinetic_energy_j\n");
}

static int csv_row(FILE *f, const pt_model *m, const pt_data *d, plot_series *plot)
{
    pt_metrics_t x;
    pt_metrics(m, d, &x);
    pt_labour_metrics l;
    pt_labour_metrics_of(m, d, &l);
    fprintf(f, "%.6f", d->time);
    for (int b = 0; b < m->nbody; b++) {
        double p[3], q[4];
        pt_body_pose(m, d, b, p, q);
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", p[0], p[1], p[2], q[0], q[1], q[2], q[3]);
    }
    if (m->neck_bushing >= 0)
        fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", x.neck_flexion / PT_DEG,
                x.neck_axial / PT_DEG, x.neck_lateral / PT_DEG, x.neck_torque[0], x.neck_torque[1],
                x.neck_torque[2], x.neck_force[0], x.neck_force[1], x.neck_force[2], x.neck_stretch);
    if (m->has_labour) fprintf(f, ",%.9g,%.6g,%.6g,%.6g", l.leading_y, l.station_cm, l.rotation_deg, l.expulsion_n);
    for (int i = 0; i < pt_tissue_count(m); i++) {
        pt_tissue_status st;
        pt_tissue_strain sn;
        pt_tissue_status_get(m, d, i, &st);
        pt_tissue_strain_get(m, d, i, &sn);
        fprintf(f, ",%.6g,%.6g,%d", sqrt(st.force[0] * st.force[0] + st.force[1] * st.force[1] + st.force[2] * st.force[2]),
                sn.max_stretch, sn.inverted);
    }
    for (int a = 0; a < m->nbody; a++)
        for (int b = 0; b < m->nbody; b++) {
            double c[3];
            if (!pt_contact_pair_exists(m, a, b)) continue;
            pt_contact_force_between(m, d, a, b, c);
            fprintf(f, ",%.6g", sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]));
        }
    fprintf(f, ",%.9g\n", x.kinetic_energy);
    return plot_append(plot, d->time, 100.0 * l.leading_y, l.rotation_deg, x.neck_flexion / PT_DEG,
                       x.neck_lateral / PT_DEG, l.expulsion_n);
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int cli_run(int argc, char **argv)
{
    run_options o;
    if (parse_options(argc, argv, &o) < 0) return 2;
    char err[8192];
    pt_spec *s = pt_spec_load(o.scenario, err, sizeof err);
    pt_model *m = s ? pt_compile(s, err, sizeof err) : NULL;
    if (!m) {
        fprintf(stderr, "partus run: %s is invalid:\n%s\n", o.scenario, err);
        pt_spec_free(s);
        return 1;
    }
    double duration = o.duration > 0 ? o.duration : pt_spec_duration(s);
    pt_spec_free(s);
    if (!(duration > 0)) {
        fprintf(stderr, "partus run: %s gives no duration_s; pass --duration S\n", o.scenario);
        pt_model_free(m);
        return 2;
    }
    char dir[1024], csv[1100], csv_tmp[1110], sum[1100], sum_tmp[1110], ev[1100], ev_tmp[1110], svg[1100], svg_tmp[1110];
    snprintf(dir, sizeof dir, "%s", o.out ? o.out : "out");
    if (!o.out) snprintf(dir, sizeof dir, "out/%s", m->name);
    snprintf(csv, sizeof csv, "%s/metrics.csv", dir);
    snprintf(sum, sizeof sum, "%s/summary.json", dir);
    snprintf(csv_tmp, sizeof csv_tmp, "%s.partial", csv);
    snprintf(sum_tmp, sizeof sum_tmp, "%s.partial", sum);
    snprintf(ev, sizeof ev, "%s/events.json", dir);
    snprintf(svg, sizeof svg, "%s/plot.svg", dir);
    snprintf(ev_tmp, sizeof ev_tmp, "%s.partial", ev);
    snprintf(svg_tmp, sizeof svg_tmp, "%s.partial", svg);
    plot_series plot = {0};
    pt_data *d = pt_data_create(m);
    FILE *f = NULL;
    int rc = 1;
    if (!d) { fprintf(stderr, "partus run: out of memory\n"); goto done; }
    if (cli_make_dirs(dir) < 0 || !(f = fopen(csv_tmp, "w"))) {
        fprintf(stderr, "partus run: cannot write in %s: %s\n", dir, strerror(errno));
        goto done;
    }
    csv_header(f, m);
    long long nsteps = (long long)(duration / m->dt + 0.5);
    long long every = (long long)(1.0 / (o.sample_hz * m->dt) + 0.5);
    if (every < 1) every = 1;
    double t0 = now_s();
    int oom = csv_row(f, m, d, &plot) < 0;
    for (long long i = 1; i <= nsteps; i++) {
        pt_step(m, d);
        if (i % every == 0 || i == nsteps) oom |= csv_row(f, m, d, &plot) < 0;
    }
    if (oom) { fprintf(stderr, "partus run: out of memory keeping the plotted series\n"); goto done; }
    double wall = now_s() - t0;
    if (fclose(f) != 0) { f = NULL; fprintf(stderr, "partus run: writing %s failed\n", csv_tmp); goto done; }
    f = NULL;
    double event_t[PT_NEVENT];
    const char *event_name[PT_NEVENT];
    for (int e = 0; e < PT_NEVENT; e++) {
        event_t[e] = pt_event_time(m, d, e);
        event_name[e] = pt_event_name(e);
    }
    if (run_write_summary(sum_tmp, m, d, o.scenario, wall) != 0 || run_write_events(ev_tmp, m, d) != 0 ||
        plot_write_svg(svg_tmp, m->name, &plot, event_t, event_name, PT_NEVENT) != 0 || rename(csv_tmp, csv) != 0 ||
        rename(sum_tmp, sum) != 0 || rename(ev_tmp, ev) != 0 || rename(svg_tmp, svg) != 0) {
        fprintf(stderr, "partus run: cannot write results in %s: %s\n", dir, strerror(errno));
        goto done;
    }
    printf("%s: %.3f s simulated in %.3f s (real-time factor %.1f), %lld warnings\n  %s\n  %s\n  %s\n  %s\n",
           m->name, d->time, wall, wall > 0 ? d->time / wall : 0.0, (long long)d->warnings, csv, sum, ev, svg);
    rc = 0;
done:
    if (f) fclose(f);
    if (rc) {
        remove(csv_tmp);
        remove(sum_tmp);
        remove(ev_tmp);
        remove(svg_tmp);
    }
    plot_free(&plot);
    pt_data_free(d);
    pt_model_free(m);
    return rc;
}
