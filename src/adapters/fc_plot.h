/* fc_plot.h: plots drawn with PLplot into memory (its "memcairo" device; the only file that includes
 * plplot.h) and written as PNG with the run's provenance in text chunks. One plot at a time. */
#ifndef FC_PLOT_H
#define FC_PLOT_H

#include <stddef.h>

enum {
  FC_C_BG = 0,
  FC_C_BLACK,
  FC_C_RED,
  FC_C_BLUE,
  FC_C_GREEN,
  FC_C_GRAY,
  FC_C_ORANGE,
  FC_C_PURPLE,
  FC_C_LIGHT,
  FC_C_CYAN
};

struct fc_prov;
typedef struct {
  const struct fc_prov *prov; /* written into the PNG's text chunks */
  int w, h, nx, ny;
  unsigned char *rgb; /* RGBA while drawing, RGB when written */
} fc_plot;

/* an image of w x h pixels divided into nx x ny panels, to carry the provenance pv */
int fc_plot_begin(fc_plot *p, const struct fc_prov *pv, int w, int h, int nx, int ny);
/* start the next panel: axes box with limits, labels (with units) and title; equal != 0 keeps
   the aspect ratio 1 */
void fc_plot_panel(fc_plot *p, double x0, double x1, double y0, double y1, int equal, const char *xlabel,
                   const char *ylabel, const char *title);
/* the same, with the right of the panel's subpage kept free for fc_plot_colorbar_right (the data
   area ends before it: a colour bar never covers data) */
void fc_plot_panel_cbar(fc_plot *p, double x0, double x1, double y0, double y1, int equal, const char *xlabel,
                        const char *ylabel, const char *title);
/* the current panel's frame drawn again, over what filled it (a heat map's cells cover the axes' box) */
void fc_plot_frame(fc_plot *p);
/* a vertical colour bar vmin..vmax (ticks and labels on its right, the title above) beside the current
   panel's axes, outside them (a panel begun by fc_plot_panel_cbar) */
void fc_plot_colorbar_right(fc_plot *p, double vmin, double vmax, const char *title);
/* a one-panel plot of n labelled rows (row k at y = n - k, top first): x axis with grid, the
   labels in the left margin (a fraction left of the width), no y axis */
void fc_plot_panel_rows(fc_plot *p, double x0, double x1, int n, const char *const *labels, double left,
                        const char *xlabel, const char *title);
/* start the next panel with no axes, world coordinates 0..1: legends and text */
void fc_plot_blank_panel(fc_plot *p, const char *title);
void fc_plot_points(fc_plot *p, int n, const double *x, const double *y, int color, double size);
void fc_plot_line(fc_plot *p, int n, const double *x, const double *y, int color, double width, int dashed);
void fc_plot_fill(fc_plot *p, int n, const double *x, const double *y, int r, int g, int b);
/* a legend inside the panel; kind 0 line, 1 point, 2 filled box, 3 dashed line; corner 0 top-right,
   1 bottom-right, 2 top-left, 3 bottom-left */
void fc_plot_legend(fc_plot *p, int n, const char *const *text, const int *color, const int *kind, int corner);
/* the corner of the panel [x0,x1]x[y0,y1] with the fewest points, for the legend; *count (when
   not NULL) gets how many points lie there, to choose between panels */
int fc_plot_best_corner(const double *x, const double *y, int n, double x0, double x1, double y0, double y1,
                        int *count);
void fc_plot_text(fc_plot *p, double x, double y, double just, const char *s);
/* a line in any colour (0..255 each) */
void fc_plot_line_rgb(fc_plot *p, int n, const double *x, const double *y, int r, int g, int b, double width,
                      int dashed);
/* an arrow from (x0,y0) to (x1,y1), head a fraction of the panel size */
void fc_plot_arrow(fc_plot *p, double x0, double y0, double x1, double y1, int color, double width);
/* the colour of u in [0,1] on a perceptually ordered ramp (dark blue - teal - yellow) */
void fc_plot_ramp(double u, int rgb[3]);
/* a vertical colour bar in the world rectangle [x0,x1]x[y0,y1] of the current panel, labelled
   vmin..vmax with five ticks and a title */
void fc_plot_colorbar(fc_plot *p, double x0, double x1, double y0, double y1, double vmin, double vmax,
                      const char *title);
/* a heat map of z (nx x ny, z[ix * ny + iy]) on cells centred at x0 + ix dx, y0 + iy dy, coloured
   on vmin..vmax (NAN cells left white); contour lines at the levels (NAN cells count as vmin) */
void fc_plot_heatmap(fc_plot *p, int nx, int ny, const double *z, double x0, double dx, double y0, double dy,
                     double vmin, double vmax);
void fc_plot_contours(fc_plot *p, int nx, int ny, const double *z, double x0, double dx, double y0, double dy,
                      const double *levels, int nlev, int color);
/* finish and write the PNG (0, or -1 with message) */
int fc_plot_end(fc_plot *p, const char *path, char *err, size_t errsz);

/* helpers: nice axis limits around data with a margin */
void fc_plot_limits(const double *v, int n, int stride, double *lo, double *hi);

#endif
