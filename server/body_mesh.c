/* Body meshes of the scene description as OBJ documents. */
#include "body_mesh.h"

#include "api_path.h"
#include "partus/proto_frame.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int carries_mesh(const pt_model *m, int b)
{
    pt_contact_mesh_info mi;
    for (int i = 0; i < pt_contact_mesh_count(m); i++)
        if (pt_contact_mesh_get(m, i, &mi) == PT_OK && mi.body == b) return 1;
    return 0;
}

int pd_body_mesh_url(char *out, size_t n, unsigned session, const pt_model *m, int b)
{
    if (!carries_mesh(m, b)) return 0;
    snprintf(out, n, "/api/sessions/%u/bodies/%d.obj", session, b);
    return 1;
}

static int put(ptp_buf *t, const char *s, int n)
{
    if (n < 0 || ptp_buf_reserve(t, (size_t)n + 1) != 0) return 0;
    memcpy(t->data + t->len, s, (size_t)n + 1);
    t->len += (size_t)n;
    return 1;
}

char *pd_body_mesh_obj(const pt_model *m, int b, size_t *len)
{
    *len = 0;
    if (!carries_mesh(m, b)) return NULL;
    ptp_buf t = {0};
    char line[128];
    int base = 1, ok = 1;
#define PUT(...) (ok = ok && put(&t, line, snprintf(line, sizeof line, __VA_ARGS__)))
    PUT("# %s: collision meshes in the body frame, m\n", m->body_name[b]);
    pt_contact_mesh_info mi;
    for (int i = 0; i < pt_contact_mesh_count(m); i++) {
        if (pt_contact_mesh_get(m, i, &mi) != PT_OK || mi.body != b) continue;
        pt_quat q = ptu_q_load(mi.quat);
        pt_vec3 o = ptu_v3_load(mi.pos);
        for (int v = 0; v < mi.nvert; v++) {
            pt_vec3 p = ptu_v3_add(o, ptu_q_rotate(q, ptu_v3_load(mi.vert + 3 * v)));
            PUT("v %.6f %.6f %.6f\n", p.x, p.y, p.z);
        }
        for (int f = 0; f < mi.ntri; f++)
            PUT("f %d %d %d\n", base + mi.tri[3 * f], base + mi.tri[3 * f + 1], base + mi.tri[3 * f + 2]);
        base += mi.nvert;
    }
#undef PUT
    if (!ok) {
        ptp_buf_free(&t);
        *len = 1;
        return NULL;
    }
    *len = t.len;
    return (char *)t.data;
}

int pd_body_mesh_path(const char *uri, unsigned *session, unsigned *body)
{
    return pd_api_path(uri, "bodies", ".obj", session, body);
}
