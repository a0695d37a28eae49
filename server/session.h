/* A simulation session: one model + data + sim thread stepping in real time. The sim thread
 * owns the engine objects; the network thread talks to it only through the queues and the
 * latest-wins frame slot below, all guarded by `lock`, and wakes it with `wake`. The sim thread
 * wakes the network thread with lws_cancel_service. */
#ifndef PARTUSD_SESSION_H
#define PARTUSD_SESSION_H

#include "contact_frame.h"
#include "frame_out.h"
#include "msg.h"
#include "tissue_frame.h"
#include "tissue_stream.h"
#include "partus/partus.h"
#include "partus/proto.h"

#include <pthread.h>
#include <stdint.h>

#define PD_NMETRIC 19
#define PD_MAX_SNAPSHOTS 8
#define PD_MAX_QUEUED_CMDS 64
#define PD_NMASK 16            /* field sets: PD_FIELD_POSES | PD_FIELD_METRICS | PD_FIELD_TISSUES | PD_FIELD_CONTACTS */

enum pd_session_state { PD_LOADING, PD_READY, PD_FAILED, PD_REPLAY };

/* Documents a session serves over HTTP: the tissue meshes, then one per body. */
#define PD_BODY_DOC PTP_MAX_TISSUES
#define PD_MAX_DOCS (PD_BODY_DOC + 32)

typedef struct pd_cmd {
    struct pd_cmd *next;
    uint64_t conn;
    int role;
    ptp_request req;     /* owned */
    char path[1024];     /* load_scenario: the resolved scenario file */
    char scenario[256];  /* load_scenario: the name the client gave */
} pd_cmd;

struct pd_record;

typedef struct pd_session {
    unsigned id;
    char scenario[256];       /* as the client named it (file name in scenario_dir) */
    char scenario_path[1024];
    char replay_path[1024];   /* replay sessions only */
    pthread_t thread;
    int thread_started;

    pthread_mutex_t lock;
    pthread_cond_t wake;
    /* ---- guarded by lock ---- */
    int stop;
    pd_cmd *cmd_head, *cmd_tail;
    int ncmd;
    pd_msgq out;              /* replies and events for the network thread */
    uint64_t slot_seq;        /* frame slot: latest published state */
    double slot_time;
    int slot_nbody;
    float *slot_pose;         /* nbody x 7 */
    float slot_metric[PD_NMETRIC];
    pd_tissue_frame slot_tissue; /* tissue displacements, sized when the model loads */
    pd_contact_frame slot_contact;
    ptp_packed slot_packed;   /* replay: a frame already encoded (moved out by the net thread) */
    int slot_has_packed;
    char *scene;              /* scene description (JSON object text), replaced on model swap */
    char *mesh[PD_MAX_DOCS];  /* documents behind the scene's mesh_url, replaced with the scene:
                                 tissue i's mesh (JSON) at i < nmesh, body b's (OBJ) at PD_BODY_DOC + b */
    size_t mesh_len[PD_MAX_DOCS];
    int nmesh;
    uint64_t scene_version;
    char *replay_view;        /* replay: the latest view event read from the file, taken by the net thread */
    int state;                /* enum pd_session_state */
    char error[2048];
    int running;
    double time_scale;
    double rom[3];            /* sim thread: largest axial rotation, flexion, extension (rad) since the last assessment row */
    double sim_time, rtf, step_time_s;
    int64_t nstep, warnings;
    int resume_running;       /* from a checkpoint: whether to continue running */

    /* ---- sim thread only ---- */
    pt_spec *spec;
    pt_model *m;
    pt_data *d;
    void *snap[PD_MAX_SNAPSHOTS];
    size_t snap_len[PD_MAX_SNAPSHOTS];
    double snap_time[PD_MAX_SNAPSHOTS];
    unsigned char *resume_ckpt; /* checkpoint image to restore after compiling */
    size_t resume_ckpt_len;
    uint64_t model_gen;       /* models loaded so far: the tissue layout of the frame slot */
    double stretch, stretch_wall; /* largest tissue stretch and when it was computed (wall s) */

    /* ---- network thread only ---- */
    uint64_t encoded_seq;
    float *net_pose;          /* copy of the slot taken by the network thread */
    int net_nbody, net_cap;
    float net_metric[PD_NMETRIC];
    double net_time;
    char *net_scene;          /* copy of scene */
    uint64_t net_scene_version;
    char *net_mesh[PD_MAX_DOCS]; /* taken over from mesh with the scene */
    size_t net_mesh_len[PD_MAX_DOCS];
    int net_nmesh;
    pd_tissue_frame net_tissue;  /* copy of slot_tissue */
    pd_contact_frame net_contact; /* copy of slot_contact */
    pd_tissue_stream tissue;     /* keyframes and deltas of the tissue blocks */
    int net_state;
    uint64_t load_conn;       /* the connection waiting for this session to load */
    json_t *load_id;
    pd_frame *latest[PD_NMASK]; /* latest encoded frame per field mask (viewers' subscriptions) */
    uint64_t latest_seq[PD_NMASK];
    int nviewers;
    struct pd_record *rec;
    char *view;               /* the latest "view" event text (set_view), NULL until one is set */
    int reaped;               /* to be removed after this service pass */
} pd_session;

/* Creates a session that will load scenario_path in its own thread (state PD_LOADING).
 * Does not start the thread. */
pd_session *pd_session_new(unsigned id, const char *scenario, const char *scenario_path);
/* Starts the sim thread (or the replay thread when replay_path is set). 0 or -1. */
int pd_session_start(pd_session *s);
/* Asks the thread to stop and joins it; the session writes a last checkpoint first. */
void pd_session_stop(pd_session *s);
void pd_session_free(pd_session *s);

/* Queues a command for the sim thread (takes cmd). PTP_OK or PTP_ERR_LIMIT when full. */
ptp_err pd_session_post(pd_session *s, pd_cmd *cmd);

/* Sim thread entry points (session_sim.c, session_replay.c). */
void *pd_session_sim_main(void *arg);
void *pd_session_replay_main(void *arg);

/* Executes one command on the sim thread; returns the reply text (malloc'd) and its result. */
char *pd_session_exec(pd_session *s, pd_cmd *cmd, ptp_err *result);

/* What a session publishes about a model, built on the sim thread when the model loads
 * (session_model.c): the pose and tissue slots sized for it, its scene description and its
 * tissue meshes. */
typedef struct {
    float *pose;
    pd_tissue_frame tissue;
    char *scene;
    char *mesh[PD_MAX_DOCS];
    size_t mesh_len[PD_MAX_DOCS];
    int nmesh;
} pd_model_out;
/* Builds it for model m of scenario `scenario` in session s. 0, or -1 when out of memory. */
int pd_model_out_build(pd_model_out *o, pd_session *s, const char *scenario, const pt_model *m);
/* Moves o into the session's slots, freeing what they held (the caller holds s->lock). */
void pd_model_out_install(pd_session *s, pd_model_out *o);
void pd_model_out_free(pd_model_out *o);

/* The scene description of a compiled model (JSON object, malloc'd text). */
char *pd_scene_json(unsigned session, const char *scenario, const pt_model *m, double frame_rate_hz);
/* Names of the PD_NMETRIC values of the metrics block, and filling them; max_stretch is the
 * largest tissue stretch (pd_tissue_stretch), which callers refresh at their own rate. */
extern const char *const pd_metric_names[PD_NMETRIC];
void pd_metric_values(const pt_model *m, const pt_data *d, double max_stretch, float out[PD_NMETRIC]);
/* Largest principal stretch over every element of every tissue (O(elements)); 0 without tissue. */
double pd_tissue_stretch(const pt_model *m, const pt_data *d);
/* The cardinal movements that have happened: [{movement, time_s[, arrest]}]. */
json_t *pd_events_json(const pt_model *m, const pt_data *d);
/* One cardinal-movement event's data. */
json_t *pd_event_json(const pt_model *m, const pt_data *d, int event);

/* Checkpoints (checkpoint.c): file per session in the state directory. */
int pd_checkpoint_write(const pd_session *s, const char *dir, char *err, size_t errsz);
/* Reads one checkpoint file: the session id, scenario and engine image. 0 or -1 with err. */
int pd_checkpoint_read(const char *path, unsigned *id, char *scenario, size_t scenario_sz, char *scenario_path,
                       size_t path_sz, int *running, double *time_scale, unsigned char **image, size_t *len,
                       char *err, size_t errsz);

#endif
