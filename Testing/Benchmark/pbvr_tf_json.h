/* Reads the opacity part of a transfer function saved from ParaView's color
 * map editor ("Save to preset" / exported JSON): the "Points" array of the
 * first preset, as (x, alpha, midpoint, sharpness) quadruples.
 *
 * The core's opacity is piecewise linear between control points, which is
 * what ParaView draws for midpoint 0.5 and sharpness 0 (its defaults). Other
 * midpoints and sharpness values are evaluated here with ParaView's own
 * curve definition at `refine` points per segment, so the piecewise-linear
 * result follows the editor's curve.
 */
#ifndef PBVR_TF_JSON_H
#define PBVR_TF_JSON_H

/* Returns the number of control points written to *x and *alpha (malloc'd,
 * the caller frees), or -1 with a message in err. */
int pbvr_tf_json_read(const char* path, double** x, double** alpha, char* err, int errlen);

#endif
