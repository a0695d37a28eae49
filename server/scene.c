/* The scene description a viewer needs before frames make sense: bodies in pose-block order,
 * their shapes, the metric names of the metrics block, the tissues and their quantum. */
#include "session.h"
#include "tissue_mesh.h"
#include "body_mesh.h"

#include <math.h>

#include <jansson.h>

const char *const pd_metric_names[PD_NMETRIC] = {
    "neck_flexion_rad", "neck_axial_rad", "neck_lateral_rad",
    "neck_torque_bend_nm", "neck_torque_twist_nm", "neck_torque_lateral_nm",
    "neck_force_x_n", "neck_force_y_n", "neck_force_z_n",
    "neck_stretch_m", "kinetic_energy_j", "sim_time_s",
    "leading_y_m", "station_cm", "rotation_deg", "expulsion_n",
    "tissue_force_n", "tissue_max_stretch", "bone_force_n",
};

double pd_tissue_stretch(const pt_model *m, const pt_data *d)
{
    double best = 0;
    for (int i = 0; i < pt_tissue_count(m); i++) best = fmax(best, pt_tissue_max_stretch(m, d, i, NULL));
    return best;
}

/* Magnitude of the total force the tissues exert on the fetal bodies (N). */
static double tissue_force(const pt_model *m, const pt_data *d)
{
    double f[3] = {0, 0, 0};
    for (int i = 0; i < pt_tissue_count(m); i++) {
        pt_tissue_status st;
        if (pt_tissue_status_get(m, d, i, &st) != PT_OK) continue;
        for (int k = 0; k < 3; k++) f[k] += st.force[k];
    }
    return sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
}

/* Magnitude of the total force the collision meshes (the bones) exert on the bodies that touch
 * them (N): in a labour scene, on the fetus. */
static double bone_force(const pt_model *m, const pt_data *d)
{
    double f[3] = {0, 0, 0};
    for (int i = 0; i < pt_contact_count(m, d); i++) {
        pt_contact c;
        if (pt_contact_get(m, d, i, &c) != PT_OK) continue;
        for (int k = 0; k < 3; k++) f[k] += c.force[k];
    }
    return sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
}

void pd_metric_values(const pt_model *m, const pt_data *d, double max_stretch, float out[PD_NMETRIC])
{
    pt_metrics_t mt;
    pt_labour_metrics lm;
    pt_metrics(m, d, &mt);
    pt_labour_metrics_of(m, d, &lm);
    const double v[PD_NMETRIC] = {mt.neck_flexion, mt.neck_axial, mt.neck_lateral,
                                  mt.neck_torque[0], mt.neck_torque[1], mt.neck_torque[2],
                                  mt.neck_force[0], mt.neck_force[1], mt.neck_force[2],
                                  mt.neck_stretch, mt.kinetic_energy, mt.time,
                                  lm.leading_y, lm.station_cm, lm.rotation_deg, lm.expulsion_n,
                                  tissue_force(m, d), max_stretch, bone_force(m, d)};
    for (int i = 0; i < PD_NMETRIC; i++) out[i] = (float)v[i];
}

json_t *pd_event_json(const pt_model *m, const pt_data *d, int event)
{
    json_t *o = json_pack("{s:s,s:f}", "movement", pt_event_name(event), "time_s", pt_event_time(m, d, event));
    if (event == PT_EV_ARREST) json_object_set_new(o, "arrest", json_string(pt_arrest_name(pt_arrest_reason(m, d))));
    return o;
}

json_t *pd_events_json(const pt_model *m, const pt_data *d)
{
    json_t *a = json_array();
    for (int i = 0; i < PT_NEVENT; i++)
        if (pt_event_time(m, d, i) >= 0) json_array_append_new(a, pd_event_json(m, d, i));
    return a;
}

static const char *shape_name(int shape)
{
    switch (shape) {
    case PT_SHAPE_SPHERE: return "sphere";
    case PT_SHAPE_ELLIPSOID: return "ellipsoid";
    case PT_SHAPE_BOX: return "box";
    case PT_SHAPE_CAPSULE: return "capsule";
    case PT_SHAPE_CYLINDER: return "cylinder";
    default: return "none";
    }
}

char *pd_scene_json(unsigned session, const char *scenario, const pt_model *m, double frame_rate_hz)
{
    json_t *bodies = json_array();
    for (int i = 0; i < m->nbody; i++) {
        const double *sz = m->body_size + 3 * i, *com = m->body_com + 3 * i;
        char url[96];
        int has_mesh = PD_BODY_DOC + i < PD_MAX_DOCS && pd_body_mesh_url(url, sizeof url, session, m, i);
        const double *sq = m->body_shape_quat + 4 * i;
        json_array_append_new(bodies, json_pack("{s:s,s:s,s:[f,f,f],s:[f,f,f,f],s:[f,f,f],s:b,s:f,s:o}", "name",
                                                m->body_name[i], "shape", shape_name(m->body_shape[i]), "size_m",
                                                sz[0], sz[1], sz[2], "shape_quat", sq[0], sq[1], sq[2], sq[3],
                                                "com_m", com[0], com[1], com[2], "fixed", m->body_fixed[i],
                                                "mass_kg", m->body_mass[i], "mesh_url",
                                                has_mesh ? json_string(url) : json_null()));
    }
    json_t *metrics = json_array();
    for (int i = 0; i < PD_NMETRIC; i++) json_array_append_new(metrics, json_string(pd_metric_names[i]));
    json_t *o = json_pack("{s:I,s:s,s:s,s:f,s:f,s:o,s:o,s:o,s:f}", "session", (json_int_t)session, "name",
                          m->name, "scenario", scenario, "dt_s", m->dt, "frame_rate_hz", frame_rate_hz, "bodies",
                          bodies, "metrics", metrics, "tissues", pd_tissue_scene_json(session, m), "quantum_m",
                          PTP_TISSUE_QUANTUM);
    /* shown by the viewer: the licence of the anatomy it draws asks for it */
    json_object_set_new(o, "credit", m->credit ? json_string(m->credit) : json_null());
    char *text = json_dumps(o, JSON_COMPACT);
    json_decref(o);
    return text;
}
