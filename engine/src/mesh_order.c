/* Renumbering a tetrahedral mesh for memory locality: reverse Cuthill-McKee on the node graph,
 * then the elements in the order of their lowest node. The TLED kernel reads each element's
 * four nodes and the gather each node's elements; with neighbours near each other in memory
 * both stay within a few cache lines of the last ones, and when the threads split elements and
 * nodes into contiguous shares, each thread's elements touch mostly its own nodes. */
#include "partus/mesh.h"

#include <stdlib.h>
#include <string.h>

/* Node adjacency in compressed rows: the other corners of every element, repeats kept (they
 * change nothing in a breadth-first search). */
typedef struct {
    int *ptr; /* nnode + 1 */
    int *adj;
} node_graph;

static int graph_build(const pt_tetmesh *m, node_graph *g)
{
    g->ptr = calloc((size_t)m->nnode + 1, sizeof *g->ptr);
    g->adj = malloc(((size_t)m->nelem * 12 + 1) * sizeof *g->adj);
    int *fill = malloc(((size_t)m->nnode + 1) * sizeof *fill);
    if (!g->ptr || !g->adj || !fill) {
        free(fill);
        return -1;
    }
    for (int k = 0; k < 4 * m->nelem; k++) g->ptr[m->elem[k] + 1] += 3;
    for (int n = 0; n < m->nnode; n++) g->ptr[n + 1] += g->ptr[n];
    memcpy(fill, g->ptr, (size_t)m->nnode * sizeof *fill);
    for (int e = 0; e < m->nelem; e++)
        for (int a = 0; a < 4; a++)
            for (int b = 0; b < 4; b++)
                if (a != b) g->adj[fill[m->elem[4 * e + a]]++] = m->elem[4 * e + b];
    free(fill);
    return 0;
}

/* Breadth-first from start over the nodes not yet seen, appending them to order[] from len;
 * each node's unseen neighbours are taken in increasing degree, ties by index. Returns the new
 * length; *last is where the last level begins and *depth the number of levels. */
static int bfs(const node_graph *g, int start, unsigned char *seen, int *order, int len, int *last, int *depth)
{
    int head = len, level_end = len + 1;
    seen[start] = 1;
    order[len++] = start;
    *last = head;
    *depth = 1;
    while (head < len) {
        if (head == level_end) *last = head, level_end = len, ++*depth;
        int v = order[head++], first = len;
        for (int k = g->ptr[v]; k < g->ptr[v + 1]; k++) {
            int w = g->adj[k];
            if (seen[w]) continue;
            seen[w] = 1;
            /* insertion by degree: a node has a few dozen neighbours */
            int deg = g->ptr[w + 1] - g->ptr[w], i = len++;
            for (; i > first; i--) {
                int u = order[i - 1], du = g->ptr[u + 1] - g->ptr[u];
                if (du < deg || (du == deg && u < w)) break;
                order[i] = u;
            }
            order[i] = w;
        }
    }
    return len;
}

/* A start far from the rest of its component (George and Liu's pseudo-peripheral node): the
 * lowest-degree node of the last level of a breadth-first search, taken while the search gets
 * deeper from it, at most 8 times. Leaves seen[] as it found it. */
static int peripheral(const node_graph *g, int start, unsigned char *seen, int *order, int len)
{
    int best_depth = 0;
    for (int it = 0; it < 8; it++) {
        int last, depth, end = bfs(g, start, seen, order, len, &last, &depth);
        int next = order[last];
        for (int i = last; i < end; i++) {
            int u = order[i];
            if (g->ptr[u + 1] - g->ptr[u] < g->ptr[next + 1] - g->ptr[next]) next = u;
        }
        for (int i = len; i < end; i++) seen[order[i]] = 0;
        if (depth <= best_depth) break;
        best_depth = depth;
        start = next;
    }
    return start;
}

static int lowest(const int c[4])
{
    int lo = c[0];
    for (int a = 1; a < 4; a++) lo = c[a] < lo ? c[a] : lo;
    return lo;
}

int pt_tetmesh_reorder(pt_tetmesh *m, int *new_of_old)
{
    node_graph g = {NULL, NULL};
    const int nn = m->nnode, ne = m->nelem;
    int *order = malloc(((size_t)nn + 1) * sizeof *order);
    unsigned char *seen = calloc((size_t)nn + 1, 1);
    double *node = malloc(((size_t)nn + 1) * 3 * sizeof *node);
    int *elem = malloc(((size_t)ne + 1) * 4 * sizeof *elem);
    int *count = calloc((size_t)nn + 1, sizeof *count);
    int rc = -1;
    if (!order || !seen || !node || !elem || !count || graph_build(m, &g) != 0) goto out;
    for (int s = 0, len = 0, last, depth; s < nn; s++)
        if (!seen[s]) len = bfs(&g, peripheral(&g, s, seen, order, len), seen, order, len, &last, &depth);
    for (int i = 0; i < nn; i++) new_of_old[order[nn - 1 - i]] = i;
    for (int n = 0; n < nn; n++) memcpy(node + 3 * new_of_old[n], m->node + 3 * n, 3 * sizeof *node);
    memcpy(m->node, node, (size_t)nn * 3 * sizeof *node);
    /* elements by their lowest new node, ties in their old order (a counting sort) */
    for (int e = 0; e < ne; e++) {
        for (int a = 0; a < 4; a++) elem[4 * e + a] = new_of_old[m->elem[4 * e + a]];
        count[lowest(elem + 4 * e) + 1]++;
    }
    for (int n = 0; n < nn - 1; n++) count[n + 1] += count[n];
    for (int e = 0; e < ne; e++) memcpy(m->elem + 4 * count[lowest(elem + 4 * e)]++, elem + 4 * e, 4 * sizeof *elem);
    rc = 0;
out:
    free(g.ptr);
    free(g.adj);
    free(order);
    free(seen);
    free(node);
    free(elem);
    free(count);
    return rc;
}
