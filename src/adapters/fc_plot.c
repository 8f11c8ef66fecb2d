/* fc_plot.c: the PLplot adapter (its cairo memory device: anti-aliased lines and fills, the
 * system's fonts) and PNG output with provenance. */
#include "fc_plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_dl.h"
#include <pthread.h>

#include <plplot.h>

/* PLplot is opened (dlopen, by its soname) when a figure is begun, not when fingercap starts: it
   brings its fonts' and drivers' libraries, a start-up cost for every command, most of which draw
   nothing. Its calls go through these pointers, under PLplot's own names. */
#ifndef FC_PLPLOT_SONAME
#define FC_PLPLOT_SONAME "libplplot.so.17"
#endif
static struct {
  __typeof__(c_plcol0) *c_plcol0;
  __typeof__(c_plwidth) *c_plwidth;
  __typeof__(c_plschr) *c_plschr;
  __typeof__(c_plvpor) *c_plvpor;
  __typeof__(c_plwind) *c_plwind;
  __typeof__(c_plgvpd) *c_plgvpd;
  __typeof__(c_plmtex) *c_plmtex;
  __typeof__(c_plgvpw) *c_plgvpw;
  __typeof__(c_plptex) *c_plptex;
  __typeof__(c_pllsty) *c_pllsty;
  __typeof__(c_plbox) *c_plbox;
  __typeof__(c_plscol0) *c_plscol0;
  __typeof__(c_plpoin) *c_plpoin;
  __typeof__(c_pladv) *c_pladv;
  __typeof__(c_plssym) *c_plssym;
  __typeof__(c_plline) *c_plline;
  __typeof__(c_pllab) *c_pllab;
  __typeof__(c_plvsta) *c_plvsta;
  __typeof__(c_plvpas) *c_plvpas;
  __typeof__(c_plssub) *c_plssub;
  __typeof__(c_plsmema) *c_plsmema;
  __typeof__(c_plsdev) *c_plsdev;
  __typeof__(c_plpsty) *c_plpsty;
  __typeof__(c_plinit) *c_plinit;
  __typeof__(c_plgspa) *c_plgspa;
  __typeof__(c_plgchr) *c_plgchr;
  __typeof__(c_plfill) *c_plfill;
  __typeof__(c_plenv) *c_plenv;
  __typeof__(c_plend) *c_plend;
  __typeof__(c_plcont) *c_plcont;
} fcpl;
static pthread_once_t fcpl_once = PTHREAD_ONCE_INIT;
static int fcpl_ok;

static void fcpl_open(void) {
  const fc_dl_sym sym[] = {{(void **)&fcpl.c_plcol0, "c_plcol0"},   {(void **)&fcpl.c_plwidth, "c_plwidth"},
                           {(void **)&fcpl.c_plschr, "c_plschr"},   {(void **)&fcpl.c_plvpor, "c_plvpor"},
                           {(void **)&fcpl.c_plwind, "c_plwind"},   {(void **)&fcpl.c_plgvpd, "c_plgvpd"},
                           {(void **)&fcpl.c_plmtex, "c_plmtex"},   {(void **)&fcpl.c_plgvpw, "c_plgvpw"},
                           {(void **)&fcpl.c_plptex, "c_plptex"},   {(void **)&fcpl.c_pllsty, "c_pllsty"},
                           {(void **)&fcpl.c_plbox, "c_plbox"},     {(void **)&fcpl.c_plscol0, "c_plscol0"},
                           {(void **)&fcpl.c_plpoin, "c_plpoin"},   {(void **)&fcpl.c_pladv, "c_pladv"},
                           {(void **)&fcpl.c_plssym, "c_plssym"},   {(void **)&fcpl.c_plline, "c_plline"},
                           {(void **)&fcpl.c_pllab, "c_pllab"},     {(void **)&fcpl.c_plvsta, "c_plvsta"},
                           {(void **)&fcpl.c_plvpas, "c_plvpas"},   {(void **)&fcpl.c_plssub, "c_plssub"},
                           {(void **)&fcpl.c_plsmema, "c_plsmema"}, {(void **)&fcpl.c_plsdev, "c_plsdev"},
                           {(void **)&fcpl.c_plpsty, "c_plpsty"},   {(void **)&fcpl.c_plinit, "c_plinit"},
                           {(void **)&fcpl.c_plgspa, "c_plgspa"},   {(void **)&fcpl.c_plgchr, "c_plgchr"},
                           {(void **)&fcpl.c_plfill, "c_plfill"},   {(void **)&fcpl.c_plenv, "c_plenv"},
                           {(void **)&fcpl.c_plend, "c_plend"},     {(void **)&fcpl.c_plcont, "c_plcont"}};
  char err[400];
  /* global: PLplot's drivers, which it opens in turn, find its symbols */
  if (fc_dl_open(FC_PLPLOT_SONAME, "libplplot.so", 1, "PLplot", "libplplot17", sym, (int)(sizeof sym / sizeof *sym),
                 err, sizeof err)) {
    fprintf(stderr, "fingercap: %s\n", err);
    return;
  }
  fcpl_ok = 1;
}
#define c_plcol0 (*fcpl.c_plcol0)
#define c_plwidth (*fcpl.c_plwidth)
#define c_plschr (*fcpl.c_plschr)
#define c_plvpor (*fcpl.c_plvpor)
#define c_plwind (*fcpl.c_plwind)
#define c_plgvpd (*fcpl.c_plgvpd)
#define c_plmtex (*fcpl.c_plmtex)
#define c_plgvpw (*fcpl.c_plgvpw)
#define c_plptex (*fcpl.c_plptex)
#define c_pllsty (*fcpl.c_pllsty)
#define c_plbox (*fcpl.c_plbox)
#define c_plscol0 (*fcpl.c_plscol0)
#define c_plpoin (*fcpl.c_plpoin)
#define c_pladv (*fcpl.c_pladv)
#define c_plssym (*fcpl.c_plssym)
#define c_plline (*fcpl.c_plline)
#define c_pllab (*fcpl.c_pllab)
#define c_plvsta (*fcpl.c_plvsta)
#define c_plvpas (*fcpl.c_plvpas)
#define c_plssub (*fcpl.c_plssub)
#define c_plsmema (*fcpl.c_plsmema)
#define c_plsdev (*fcpl.c_plsdev)
#define c_plpsty (*fcpl.c_plpsty)
#define c_plinit (*fcpl.c_plinit)
#define c_plgspa (*fcpl.c_plgspa)
#define c_plgchr (*fcpl.c_plgchr)
#define c_plfill (*fcpl.c_plfill)
#define c_plenv (*fcpl.c_plenv)
#define c_plend (*fcpl.c_plend)
#define c_plcont (*fcpl.c_plcont)

#include "fc_io.h"
#include "fc_png.h"

static const int palette[10][3] = {{255, 255, 255}, {0, 0, 0},      {200, 30, 30},  {30, 70, 200},   {20, 140, 60},
                                   {120, 120, 120}, {230, 130, 20}, {130, 40, 160}, {215, 215, 215}, {0, 160, 190}};

int fc_plot_begin(fc_plot *p, const struct fc_prov *pv, int w, int h, int nx, int ny) {
  pthread_once(&fcpl_once, fcpl_open);
  if (!fcpl_ok) return -1;
  p->prov = pv;
  p->w = w;
  p->h = h;
  p->nx = nx;
  p->ny = ny;
  /* RGBA, which the memcairo device draws on (white, opaque) */
  p->rgb = malloc((size_t)w * (size_t)h * 4);
  if (!p->rgb) return -1;
  memset(p->rgb, 255, (size_t)w * (size_t)h * 4);
  plsdev("memcairo");
  plsmema(w, h, p->rgb);
  for (int i = 0; i < 10; i++) plscol0(i, palette[i][0], palette[i][1], palette[i][2]);
  plssub(nx, ny);
  plinit();
  return 0;
}

void fc_plot_panel(fc_plot *p, double x0, double x1, double y0, double y1, int equal, const char *xl, const char *yl,
                   const char *title) {
  (void)p;
  plcol0(FC_C_BLACK);
  plwidth(1);
  plschr(0, p->nx * p->ny > 2 ? 0.8 : p->nx * p->ny > 1 ? 0.9 : 1.0);
  plenv(x0, x1, y0, y1, equal ? 1 : 0, 2); /* axes box with a grid */
  pllab(xl, yl, title);
}

/* the current subpage's extent in normalized device coordinates (plgvpd's), to turn a viewport that
   plgvpd reports into the subpage coordinates plvpor takes */
static void subpage_ndc(double *x0, double *x1, double *y0, double *y1) {
  double vx0, vx1, vy0, vy1, wx0, wx1, wy0, wy1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  plvpor(0, 1, 0, 1);
  plgvpd(x0, x1, y0, y1);
  const double w = *x1 - *x0, h = *y1 - *y0;
  plvpor((vx0 - *x0) / w, (vx1 - *x0) / w, (vy0 - *y0) / h, (vy1 - *y0) / h); /* as it was */
  if (wx1 != wx0 && wy1 != wy0) plwind(wx0, wx1, wy0, wy1);
}

void fc_plot_panel_cbar(fc_plot *p, double x0, double x1, double y0, double y1, int equal, const char *xl,
                        const char *yl, const char *title) {
  plcol0(FC_C_BLACK);
  plwidth(1);
  plschr(0, p->nx * p->ny > 2 ? 0.8 : p->nx * p->ny > 1 ? 0.9 : 1.0);
  pladv(0);
  plvsta(); /* the standard margins for the labels, then the right 16 % of the subpage kept for the bar */
  double s0, s1, t0, t1, vx0, vx1, vy0, vy1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  subpage_ndc(&s0, &s1, &t0, &t1);
  const double u0 = (vx0 - s0) / (s1 - s0), u1 = (vx1 - s0) / (s1 - s0) - 0.16, w0 = (vy0 - t0) / (t1 - t0),
               w1 = (vy1 - t0) / (t1 - t0);
  if (equal) plvpas(u0, u1, w0, w1, (y1 - y0) / (x1 - x0)); /* the largest box of the data's aspect */
  else plvpor(u0, u1, w0, w1);
  plwind(x0, x1, y0, y1);
  plbox("bcgnst", 0, 0, "bcgnstv", 0, 0);
  pllab(xl, yl, title);
}

void fc_plot_frame(fc_plot *p) {
  (void)p;
  plcol0(FC_C_BLACK);
  plwidth(2);
  plbox("bc", 0, 0, "bc", 0, 0);
  plwidth(1);
}

void fc_plot_colorbar_right(fc_plot *p, double vmin, double vmax, const char *title) {
  (void)p;
  double vx0, vx1, vy0, vy1, wx0, wx1, wy0, wy1, s0, s1, t0, t1;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  subpage_ndc(&s0, &s1, &t0, &t1);
  const double sw = s1 - s0, sh = t1 - t0;
  const double u1 = (vx1 - s0) / sw, w0 = (vy0 - t0) / sh, w1 = (vy1 - t0) / sh;
  if (!(vmax > vmin)) vmax = vmin + 1;
  plvpor(u1 + 0.03, u1 + 0.06, w0 + 0.1 * (w1 - w0), w1 - 0.1 * (w1 - w0));
  plwind(0, 1, vmin, vmax);
  const int nb = 64;
  for (int i = 0; i < nb; i++) {
    double a = vmin + (vmax - vmin) * i / nb, b = vmin + (vmax - vmin) * (i + 1) / nb;
    double fx[4] = {0, 1, 1, 0}, fy[4] = {a, a, b, b};
    int c[3];
    fc_plot_ramp((i + 0.5) / nb, c);
    fc_plot_fill(p, 4, fx, fy, c[0], c[1], c[2]);
  }
  plcol0(FC_C_BLACK);
  plschr(0, 0.7);
  plbox("bc", 0, 0, "bcmstv", 0, 0);
  plmtex("t", 1.8, 0.5, 0.5, title);
  plvpor((vx0 - s0) / sw, u1, w0, w1); /* the panel's own, for what is drawn after */
  plwind(wx0, wx1, wy0, wy1);
}

void fc_plot_panel_rows(fc_plot *p, double x0, double x1, int n, const char *const *labels, double left, const char *xl,
                        const char *title) {
  (void)p;
  plcol0(FC_C_BLACK);
  plwidth(1);
  plschr(0, 0.75);
  pladv(0);
  plvpor(left, 0.97, 0.10, 0.90);
  double y0 = 0.3, y1 = n + 0.7;
  plwind(x0, x1, y0, y1);
  plbox("bcgnst", 0, 0, "bc", 0, 0);
  plmtex("b", 3.0, 0.5 - 0.5 * left / (0.97 - left), 0.5, xl); /* centred on the page: the labels take the left */
  plmtex("t", 1.5, 0.5, 0.5, title);
  for (int k = 0; k < n; k++) plmtex("lv", 0.8, ((n - k) - y0) / (y1 - y0), 1.0, labels[k]);
}

void fc_plot_blank_panel(fc_plot *p, const char *title) {
  (void)p;
  plcol0(FC_C_BLACK);
  plschr(0, p->nx * p->ny > 2 ? 0.8 : 1.0);
  /* the whole subpage as a 0..1 window, no box or axes: for legends and notes */
  pladv(0);
  plvpor(0.02, 0.98, 0.04, 0.90);
  plwind(0, 1, 0, 1);
  plmtex("t", 1.5, 0.5, 0.5, title);
}

void fc_plot_points(fc_plot *p, int n, const double *x, const double *y, int color, double size) {
  (void)p;
  plcol0(color);
  if (n > 2000) { /* many points: a dot each (a round-capped pen stroke), not a text glyph laid out per point, and
                     one dot per pixel of the panel (a second there draws nothing new): the figure's cost stops
                     growing with the points once they fill the panel */
    double wx0, wx1, wy0, wy1, vx0, vx1, vy0, vy1;
    plgvpw(&wx0, &wx1, &wy0, &wy1);
    plgvpd(&vx0, &vx1, &vy0, &vy1);
    const int W = (int)((vx1 - vx0) * p->w) + 2, H = (int)((vy1 - vy0) * p->h) + 2;
    unsigned char *seen = W > 0 && H > 0 && wx1 != wx0 && wy1 != wy0 ? calloc((size_t)W * (size_t)H, 1) : NULL;
    double *kx = seen ? malloc(sizeof(double) * (size_t)n) : NULL,
           *ky = seen ? malloc(sizeof(double) * (size_t)n) : NULL;
    int nk = 0;
    for (int i = 0; kx && ky && i < n; i++) {
      const int a = (int)((x[i] - wx0) / (wx1 - wx0) * (W - 2)), b = (int)((y[i] - wy0) / (wy1 - wy0) * (H - 2));
      if (a < 0 || b < 0 || a >= W || b >= H || seen[(size_t)b * W + a]) continue;
      seen[(size_t)b * W + a] = 1;
      kx[nk] = x[i];
      ky[nk++] = y[i];
    }
    plwidth(2.5 * size + 0.5);
    if (kx && ky) plpoin(nk, kx, ky, -1);
    else plpoin(n, x, y, -1);
    plwidth(1);
    free(seen);
    free(kx);
    free(ky);
    return;
  }
  plssym(0, size);
  plpoin(n, x, y, 17); /* filled dot */
  plssym(0, 1);
}

void fc_plot_line(fc_plot *p, int n, const double *x, const double *y, int color, double width, int dashed) {
  (void)p;
  plcol0(color);
  plwidth(width);
  pllsty(dashed ? 2 : 1);
  plline(n, x, y);
  pllsty(1);
  plwidth(1);
}

void fc_plot_fill(fc_plot *p, int n, const double *x, const double *y, int r, int g, int b) {
  (void)p;
  if (n < 3) return;
  plscol0(15, r, g, b);
  plcol0(15);
  plpsty(0); /* solid */
  plfill(n, x, y);
}

/* a legend drawn in world coordinates in one corner of the current panel: a white box, then per
   entry a sample (line, dot or filled box) and its text */
void fc_plot_legend(fc_plot *p, int n, const char *const *text, const int *color, const int *kind, int corner) {
  PLFLT x0, x1, y0, y1;
  plgvpw(&x0, &x1, &y0, &y1);
  double W = x1 - x0, H = y1 - y0, lh = 0.065 * H, sw = 0.08 * W;
  /* the box fits the longest text: PLplot's character height (mm) in pixels of this subpage;
     a Hershey character is about 0.8 of its height wide */
  plschr(0, 0.65);
  PLFLT dx0, dx1, dy0, dy1, sx0, sx1, sy0, sy1, cdef, cht;
  plgvpd(&dx0, &dx1, &dy0, &dy1);
  plgspa(&sx0, &sx1, &sy0, &sy1);
  plgchr(&cdef, &cht);
  double px_per_mm = (sx1 > sx0) ? ((double)p->w / p->nx) / (sx1 - sx0) : 1;
  double vp_px = (dx1 - dx0) * p->w, tmax = 0;
  for (int i = 0; i < n; i++) {
    double l = 0.8 * cht * px_per_mm * (double)strlen(text[i]);
    if (l > tmax) tmax = l;
  }
  double boxw = 0.06 * W + sw + (vp_px > 0 ? tmax / vp_px * W : 0.5 * W);
  if (boxw > 0.96 * W) boxw = 0.96 * W;
  double boxh = lh * n + 0.03 * H;
  int right = !(corner & 2), top = !(corner & 1);
  double bx0 = right ? x1 - 0.02 * W - boxw : x0 + 0.02 * W;
  double by1 = top ? y1 - 0.02 * H : y0 + 0.02 * H + boxh;
  double bx[5] = {bx0, bx0 + boxw, bx0 + boxw, bx0, bx0}, by[5] = {by1, by1, by1 - boxh, by1 - boxh, by1};
  fc_plot_fill(p, 4, bx, by, 255, 255, 255);
  fc_plot_line(p, 5, bx, by, FC_C_BLACK, 1, 0);
  for (int i = 0; i < n; i++) {
    double yc = by1 - 0.015 * H - lh * (i + 0.5), xs = bx0 + 0.02 * W;
    if (kind[i] == 0 || kind[i] == 3) {
      double lx[2] = {xs, xs + sw}, ly[2] = {yc, yc};
      fc_plot_line(p, 2, lx, ly, color[i], 2, kind[i] == 3);
    } else if (kind[i] == 1) {
      double px[1] = {xs + 0.5 * sw}, py[1] = {yc};
      fc_plot_points(p, 1, px, py, color[i], 0.8);
    } else {
      double fx[4] = {xs, xs + sw, xs + sw, xs},
             fy[4] = {yc + 0.25 * lh, yc + 0.25 * lh, yc - 0.25 * lh, yc - 0.25 * lh};
      const int *rgb = palette[color[i]];
      fc_plot_fill(p, 4, fx, fy, rgb[0], rgb[1], rgb[2]);
    }
    plcol0(FC_C_BLACK);
    plptex(xs + sw + 0.02 * W, yc - 0.012 * H, 1, 0, 0, text[i]);
  }
}

void fc_plot_text(fc_plot *p, double x, double y, double just, const char *s) {
  (void)p;
  plcol0(FC_C_BLACK);
  plschr(0, 0.7);
  plptex(x, y, 1, 0, just, s);
}

int fc_plot_end(fc_plot *p, const char *path, char *err, size_t errsz) {
  plend();
  /* RGBA to RGB in place (the image is opaque) */
  const size_t n = (size_t)p->w * (size_t)p->h;
  for (size_t i = 0; i < n; i++) {
    p->rgb[3 * i] = p->rgb[4 * i];
    p->rgb[3 * i + 1] = p->rgb[4 * i + 1];
    p->rgb[3 * i + 2] = p->rgb[4 * i + 2];
  }
  const char *keys[8], *vals[8];
  char bufs[8][512];
  int k = fc_prov_chunks(p->prov, keys, vals, bufs);
  int r = fc_png_write(path, p->rgb, p->w, p->h, keys, vals, k, err, errsz);
  free(p->rgb);
  p->rgb = NULL;
  return r;
}

int fc_plot_best_corner(const double *x, const double *y, int n, double x0, double x1, double y0, double y1,
                        int *count) {
  int cnt[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; i++) {
    double u = (x[i] - x0) / (x1 - x0), v = (y[i] - y0) / (y1 - y0);
    for (int c = 0; c < 4; c++) {
      int inx = c & 2 ? u < 0.45 : u > 0.55, iny = c & 1 ? v < 0.35 : v > 0.65;
      if (inx && iny) cnt[c]++;
    }
  }
  int best = 0;
  for (int c = 1; c < 4; c++)
    if (cnt[c] < cnt[best]) best = c;
  if (count) *count = cnt[best];
  return best;
}

void fc_plot_limits(const double *v, int n, int stride, double *lo, double *hi) {
  double a = 1e300, b = -1e300;
  for (int i = 0; i < n; i++) {
    double x = v[(size_t)i * (size_t)stride];
    if (x < a) a = x;
    if (x > b) b = x;
  }
  if (n == 0) {
    a = 0;
    b = 1;
  }
  double m = 0.08 * (b - a);
  if (m <= 0) m = fabs(a) > 0 ? 0.1 * fabs(a) : 1;
  *lo = a - m;
  *hi = b + m;
}

void fc_plot_line_rgb(fc_plot *p, int n, const double *x, const double *y, int r, int g, int b, double width,
                      int dashed) {
  (void)p;
  plscol0(15, r, g, b);
  plcol0(15);
  plwidth(width);
  pllsty(dashed ? 2 : 1);
  plline(n, x, y);
  pllsty(1);
  plwidth(1);
}

void fc_plot_arrow(fc_plot *p, double x0, double y0, double x1, double y1, int color, double width) {
  PLFLT wx0, wx1, wy0, wy1;
  plgvpw(&wx0, &wx1, &wy0, &wy1);
  double lx[2] = {x0, x1}, ly[2] = {y0, y1};
  fc_plot_line(p, 2, lx, ly, color, width, 0);
  /* the head in screen-proportional units, so it keeps its shape in unequal axes */
  double sx = wx1 - wx0, sy = wy1 - wy0;
  double ux = (x1 - x0) / sx, uy = (y1 - y0) / sy, L = sqrt(ux * ux + uy * uy);
  if (L < 1e-9) return;
  ux /= L;
  uy /= L;
  double h = 0.035 < 0.4 * L ? 0.035 : 0.4 * L;
  double hx[3] = {x1, x1 - (h * ux - 0.5 * h * uy) * sx, x1 - (h * ux + 0.5 * h * uy) * sx};
  double hy[3] = {y1, y1 - (h * uy + 0.5 * h * ux) * sy, y1 - (h * uy - 0.5 * h * ux) * sy};
  const int *c = palette[color];
  fc_plot_fill(p, 3, hx, hy, c[0], c[1], c[2]);
}

void fc_plot_ramp(double u, int rgb[3]) {
  /* a few stops of viridis, linearly interpolated */
  static const double st[6][3] = {{68, 1, 84},   {59, 82, 139},  {33, 145, 140},
                                  {94, 201, 98}, {190, 223, 38}, {253, 231, 37}};
  if (!(u >= 0)) u = 0;
  if (u > 1) u = 1;
  double s = u * 5;
  int i = (int)s;
  if (i > 4) i = 4;
  double f = s - i;
  for (int c = 0; c < 3; c++) rgb[c] = (int)lround(st[i][c] + f * (st[i + 1][c] - st[i][c]));
}

void fc_plot_colorbar(fc_plot *p, double x0, double x1, double y0, double y1, double vmin, double vmax,
                      const char *title) {
  int nb = 64;
  for (int i = 0; i < nb; i++) {
    double a = y0 + (y1 - y0) * i / nb, b = y0 + (y1 - y0) * (i + 1) / nb;
    double fx[4] = {x0, x1, x1, x0}, fy[4] = {a, a, b, b};
    int c[3];
    fc_plot_ramp((i + 0.5) / nb, c);
    fc_plot_fill(p, 4, fx, fy, c[0], c[1], c[2]);
  }
  double bx[5] = {x0, x1, x1, x0, x0}, by[5] = {y0, y0, y1, y1, y0};
  fc_plot_line(p, 5, bx, by, FC_C_BLACK, 1, 0);
  plcol0(FC_C_BLACK);
  plschr(0, 0.6);
  for (int k = 0; k <= 4; k++) {
    char buf[32];
    double v = vmin + (vmax - vmin) * k / 4, y = y0 + (y1 - y0) * k / 4;
    snprintf(buf, sizeof buf, "%.3g", v);
    plptex(x1 + 0.15 * (x1 - x0), y, 1, 0, 0, buf);
  }
  plptex(0.5 * (x0 + x1), y1 + 0.04 * (y1 - y0), 1, 0, 0.5, title);
}

void fc_plot_heatmap(fc_plot *p, int nx, int ny, const double *z, double x0, double dx, double y0, double dy,
                     double vmin, double vmax) {
  for (int i = 0; i < nx; i++)
    for (int j = 0; j < ny; j++) {
      double v = z[i * ny + j];
      if (isnan(v)) continue;
      double xc = x0 + i * dx, yc = y0 + j * dy;
      double fx[4] = {xc - 0.5 * dx, xc + 0.5 * dx, xc + 0.5 * dx, xc - 0.5 * dx};
      double fy[4] = {yc - 0.5 * dy, yc - 0.5 * dy, yc + 0.5 * dy, yc + 0.5 * dy};
      int c[3];
      fc_plot_ramp(vmax > vmin ? (v - vmin) / (vmax - vmin) : 0.5, c);
      fc_plot_fill(p, 4, fx, fy, c[0], c[1], c[2]);
    }
}

typedef struct {
  double x0, dx, y0, dy;
} grid_map;
static void grid_tr(PLFLT x, PLFLT y, PLFLT *tx, PLFLT *ty, PLPointer d) {
  const grid_map *g = d;
  *tx = g->x0 + x * g->dx;
  *ty = g->y0 + y * g->dy;
}

void fc_plot_contours(fc_plot *p, int nx, int ny, const double *z, double x0, double dx, double y0, double dy,
                      const double *levels, int nlev, int color) {
  (void)p;
  if (nx < 2 || ny < 2 || nlev < 1) return;
  double vmin = 1e300;
  for (int i = 0; i < nx * ny; i++)
    if (!isnan(z[i]) && z[i] < vmin) vmin = z[i];
  PLFLT **f = malloc(sizeof(PLFLT *) * (size_t)nx);
  for (int i = 0; i < nx; i++) {
    f[i] = malloc(sizeof(PLFLT) * (size_t)ny);
    for (int j = 0; j < ny; j++) f[i][j] = isnan(z[i * ny + j]) ? vmin : z[i * ny + j];
  }
  grid_map g = {x0, dx, y0, dy};
  plcol0(color);
  plwidth(1);
  plcont((PLFLT_MATRIX)f, nx, ny, 1, nx, 1, ny, levels, nlev, grid_tr, &g);
  for (int i = 0; i < nx; i++) free(f[i]);
  free(f);
}
