/* The servo's trace: one CSV row per device per tick, handed from the servo threads to a
 * writer thread through one single-producer ring per device, so that the servo never waits
 * on the disk (rows are dropped and counted when the writer falls behind). The replay backend
 * reads these files back. t_s is CLOCK_MONOTONIC in seconds; latch holds ptt_latch bits. Columns:
 *   t_s,device,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,fx_n,fy_n,fz_n,gain,latch,energy_j,buttons,model_seq,age_s,pc
 * (pc: 1 when the passivity controller changed the force at that tick). */
#ifndef PTB_TRACE_H
#define PTB_TRACE_H

#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>

#include "protocol.h"

#define PTB_TRACE_HEADER \
    "t_s,device,x_m,y_m,z_m,vx_m_s,vy_m_s,vz_m_s,fx_n,fy_n,fz_n,gain,latch,energy_j,buttons,model_seq,age_s,pc"
#define PTB_TRACE_RING 16384 /* rows per device, a power of two */

typedef struct {
    double t, pos[3], vel[3], force[3], gain, energy, age;
    uint32_t latch, buttons, model_seq;
    int device, pc;
} ptb_trace_row;

typedef struct {
    ptb_trace_row rows[PTB_TRACE_RING];
    _Atomic uint64_t head, tail;
    _Atomic uint64_t dropped;
} ptb_trace_ring;

typedef struct {
    FILE *f;
    pthread_t thread;
    atomic_int running;
    ptb_trace_ring ring[PTB_MAX_DEVICES];
} ptb_trace;

/* Opens path for writing and starts the writer thread; -1 with a message on error. */
int ptb_trace_open(ptb_trace *t, const char *path, char *err, size_t errsz);

/* From the servo thread of row->device: queue one row (never blocks). */
void ptb_trace_push(ptb_trace *t, const ptb_trace_row *row);

/* Stops the writer, writes what is queued and closes the file; returns rows dropped. */
uint64_t ptb_trace_close(ptb_trace *t);

#endif
