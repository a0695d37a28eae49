/* The latest-wins slot under contention: a reader never sees a torn value and versions only
 * go forwards. The writer fills every word with the same counter, so a mixed copy shows. */
#include <pthread.h>
#include <stdatomic.h>
#include <string.h>

#include "check.h"
#include "seqlock.h"

#define WORDS (PTB_SLOT_BYTES / 8)
#define WRITES 200000

static ptb_slot slot;
static atomic_int writer_done;

static void *writer(void *arg)
{
    (void)arg;
    uint64_t v[WORDS];
    for (uint64_t i = 1; i <= WRITES; i++) {
        for (int k = 0; k < WORDS; k++) v[k] = i;
        ptb_slot_write(&slot, v, sizeof v);
    }
    atomic_store(&writer_done, 1);
    return NULL;
}

typedef struct {
    long torn, backwards, reads;
} reader_result;

static void *reader(void *arg)
{
    reader_result *r = arg;
    uint32_t last = 0;
    uint64_t v[WORDS];
    while (!atomic_load(&writer_done)) {
        uint32_t ver = ptb_slot_read(&slot, v, sizeof v);
        r->reads++;
        if (ver < last) r->backwards++;
        last = ver;
        for (int k = 1; k < WORDS; k++)
            if (v[k] != v[0]) {
                r->torn++;
                break;
            }
        /* Version n holds the n-th write. */
        if (ver != 0 && v[0] != ver) r->torn++;
    }
    return NULL;
}

static void no_torn_reads(void)
{
    ptb_slot_init(&slot);
    atomic_store(&writer_done, 0);
    pthread_t w, rd[2];
    reader_result res[2];
    memset(res, 0, sizeof res);
    for (int i = 0; i < 2; i++) pthread_create(&rd[i], NULL, reader, &res[i]);
    pthread_create(&w, NULL, writer, NULL);
    pthread_join(w, NULL);
    for (int i = 0; i < 2; i++) pthread_join(rd[i], NULL);
    for (int i = 0; i < 2; i++) {
        CHECK_MSG(res[i].torn == 0, "reader %d saw %ld torn values in %ld reads", i, res[i].torn, res[i].reads);
        CHECK_EQ_INT(res[i].backwards, 0);
        CHECK(res[i].reads > 0);
    }
    uint64_t v[WORDS];
    CHECK_EQ_INT(ptb_slot_read(&slot, v, sizeof v), WRITES);
    CHECK_EQ_INT(v[WORDS - 1], WRITES);
}

static void partial_payloads(void)
{
    ptb_slot s;
    ptb_slot_init(&s);
    char out[13] = "xxxxxxxxxxxx";
    CHECK_EQ_INT(ptb_slot_read(&s, out, 12), 0);
    CHECK(memcmp(out, "\0\0\0\0\0\0\0\0\0\0\0\0", 12) == 0);
    ptb_slot_write(&s, "hello, slot!", 12);
    CHECK_EQ_INT(ptb_slot_read(&s, out, 12), 1);
    CHECK(memcmp(out, "hello, slot!", 12) == 0);
}

CHECK_MAIN("bridge_seqlock", CASE(no_torn_reads), CASE(partial_payloads))
