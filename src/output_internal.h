/* output_internal.h — what the writers of a run's outputs share (output.c,
 * xyz.c, outset.c, checkpoint.c, scene_run.c). Not installed. */
#ifndef SAND_OUTPUT_INTERNAL_H
#define SAND_OUTPUT_INTERNAL_H
#include <stdio.h>
#include "internal.h"
#include "sand.h"

/* Write s with its control characters escaped (\n, \t, \r, \xHH), '\'
 * doubled and, when quote, '"' escaped: header text from the input (a
 * scene's source path, its name) never starts a line of its own. */
SAND_INTERNAL void sand_put_escaped(FILE *fp, const char *s, int quote);

/* The event log writer without its header (a resumed run's file has it). */
SAND_INTERNAL int sand_event_log_new(sand_event_log **log, FILE *fp, double dt);

/* The output set of one run (outset.c): files written in DIR/.sand-partial
 * and moved into DIR all together once complete, with DIR/manifest.txt
 * naming them and the run; DIR locked meanwhile. */
#define SAND_OUTSET_MAX 12
#define SAND_OUTSET_STAGE ".sand-partial"
#define SAND_CHECKPOINT_NAME "checkpoint"
typedef struct sand_outset {
    char dir[SAND_SCENE_PATH_MAX];
    char stage[SAND_SCENE_PATH_MAX + 32];  /* DIR/.sand-partial */
    char run[20];                          /* the run id */
    int dir_fd;                            /* DIR, locked; -1: none */
    int staged;                            /* the stage exists (ours) */
    int n;
    struct output_file {
        char name[64];
        char path[SAND_SCENE_PATH_MAX + 128]; /* in the stage */
        FILE *fp;
    } f[SAND_OUTSET_MAX];
    /* Files written whole and closed (ParaView frames), any number. */
    char (*whole)[64];
    int n_whole, cap_whole;
} sand_outset;

/* Lock DIR (created if missing) and make the stage. resume: the stage
 * must hold a checkpoint; else a stale stage is removed, and one with a
 * checkpoint refused (SAND_EINVAL: resume it or remove it). */
SAND_INTERNAL int sand_outset_begin(sand_outset *o, const char *dir, const char *run, int resume);
/* A new file of the set, in the stage (NULL and the message on failure). */
SAND_INTERNAL FILE *sand_outset_open(sand_outset *o, const char *name);
/* A file of the set written whole at once (a ParaView frame), in the
 * stage; sand_outset_close_whole completes it (on disk) and adds it to
 * the set. */
SAND_INTERNAL FILE *sand_outset_open_whole(sand_outset *o, const char *name);
SAND_INTERNAL int sand_outset_close_whole(sand_outset *o, FILE *fp, const char *name);
/* A whole file the unfinished run completed before its checkpoint: it
 * must be in the stage. */
SAND_INTERNAL int sand_outset_adopt_whole(sand_outset *o, const char *name);
/* A file of the unfinished run, cut to its length at the checkpoint. */
SAND_INTERNAL FILE *sand_outset_reopen(sand_outset *o, const char *name, long long length);
/* Where fp writes (for messages). */
SAND_INTERNAL const char *sand_outset_path(const sand_outset *o, const FILE *fp);
/* Every file flushed to disk; lengths[k] (may be NULL): file k's length. */
SAND_INTERNAL int sand_outset_sync(sand_outset *o, long long *lengths);
/* Close every file, check them and their targets, move them into DIR with
 * the manifest, remove what the earlier manifest named and this run did
 * not write, remove the stage, unlock. On failure nothing is moved. */
SAND_INTERNAL int sand_outset_commit(sand_outset *o, const char *scene);
/* Whether DIR holds the finished run `run` (its manifest names it and
 * every file it lists is there). */
SAND_INTERNAL int sand_outset_done(const char *dir, const char *run);
/* Close every file, remove the stage unless keep (a checkpoint to resume
 * from), unlock. */
SAND_INTERNAL void sand_outset_abort(sand_outset *o, int keep);

/* ParaView output (vtp.c): a frame of the simulation as VTK XML PolyData,
 * and the .pvd collection of the frames with their times. */
SAND_INTERNAL int sand_vtp_write(FILE *fp, const sand_output_info *info, const sand_sim *sim);
SAND_INTERNAL int sand_pvd_begin(FILE *fp, const sand_output_info *info);
SAND_INTERNAL int sand_pvd_add(FILE *fp, double t, const char *file);
SAND_INTERNAL int sand_pvd_end(FILE *fp);

#endif
