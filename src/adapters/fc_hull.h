/* fc_hull.h: convex hulls (CGAL behind a plain-C interface; the only C++ unit of fingercap).
 * A point set's dimension is found first (singular values of the centred points, GSL): a 3-D set
 * is hulled with CGAL::convex_hull_3 and measured (volume, area); a flat set is reported with its
 * dimension and its area (2-D hull in its plane) or length, never as a crash. */
#ifndef FC_HULL_H
#define FC_HULL_H

#include <stddef.h>

typedef struct {
  int dim;       /* 0 point, 1 segment, 2 polygon, 3 polytope */
  double volume; /* N^3 (or the points' unit cubed); 0 below dim 3 */
  double area;   /* surface area (dim 3) or polygon area (dim 2) */
  double length; /* dim 1: the segment's length */
  int nv, nf;
  double *v; /* nv x 3 hull vertices */
  int *f;    /* nf x 3 triangles (indices into v), outward; dim 3 only */
} fc_hull;

/* 0, or -1 with a message (CGAL failure, memory) */
int fc_hull3(const double *pts, int n, fc_hull *h, char *err, size_t errsz);
/* the zonotope of n generators g (a corner's bit i set adds g[i]) from its structure: corners are
   its 2^n corner points (index: the bit mask). The same polytope as fc_hull3 of the corners, in the
   same canonical form, without the general hull's exact arithmetic; degenerate generator sets
   (parallel, flat, nearly coplanar) are passed to fc_hull3. 0, or -1 with a message */
int fc_zonotope3(const double *corners, int n, const double (*g)[3], fc_hull *h, char *err, size_t errsz);
void fc_hull_free(fc_hull *h);
/* max over the hull's vertices of d . v */
double fc_hull_support(const fc_hull *h, const double d[3]);
/* 2-D convex hull of n points (x, y interleaved): counter-clockwise polygon into poly (2 x
 * returned count, caller's buffer of 2n), area into *area. Returns the number of hull points. */
int fc_hull2(const double *xy, int n, double *poly, double *area);

#endif
