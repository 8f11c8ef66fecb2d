/* fc_render.h: pictures of the finger. A side view (x distal, y palmar drawn
 * downward) and a top view (x distal, z radial) of the bones and joints, the tendons and the
 * extensor network drawn along schematic paths, coloured by tension (with a colour bar), slack
 * elements dashed, and the fingertip force arrow when in contact.
 *
 * The model has no geometry of its paths, only moment arms, so the paths are schematic: an
 * element runs along the bones from where it starts to where it ends, at its moment arm from the
 * joint axes where it crosses them (palmar for a flexor, dorsal for an extensor; radial or ulnar by
 * its ab-ad moment arm), and the nodes of the network sit between the joints their elements
 * cross. Distances along the bones are true; offsets across them are the moment arms. */
#ifndef FC_RENDER_H
#define FC_RENDER_H

#include <stddef.h>

#include "fc_io.h"
#include "fc_net.h"
#include "fc_plot.h"

typedef struct {
  const char *title;
  const double *force; /* the force the finger exerts on the environment, base frame, N (NULL: none) */
  double tmax;         /* tension of the top of the colour scale, N (0: the largest in the state) */
} fc_render_opts;

/* draw into the next two panels of p (side view, then top view) */
void fc_render_panels(fc_plot *p, const fc_model *m, const fc_netout *o, const double q[FC_NJ],
                      const fc_render_opts *ro);

/* one picture (1 column, 2 rows) written to path; 0 or -1 with message */
int fc_render_png(const fc_model *m, const fc_netout *o, const double q[FC_NJ], const fc_render_opts *ro,
                  const fc_prov *pv, const char *path, char *err, size_t errsz);

/* the unloaded network at a posture (zero tensions), for drawing a bare posture */
void fc_render_bare(const fc_model *m, const double q[FC_NJ], fc_netout *o);

/* the schematic path of element k: up to 24 points (base frame, mm); returns the count */
int fc_render_path(const fc_model *m, const fc_netout *o, int k, double pts[][3]);
/* every element's path at once (the layout made once): pts[e], np[e] points for e < m->ne */
void fc_render_paths(const fc_model *m, const fc_netout *o, double (*pts)[24][3], int *np);

#endif
