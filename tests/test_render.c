/* test_render.c: pictures of the finger (fc_render). A tendon crosses a joint at its moment arm
 * on the side its sign says; the command draws a solved state (with provenance), the frames of a
 * sequence, and refuses a bad posture without writing. */
#include "fc_test.h"

#include "fc_render.h"

#include <png.h>

#define ERRF fc_tmp("render_err.txt")
static int run_cli(const char *args) { return fc_run_cli(args, fc_tmp("render_out.txt"), ERRF); }

/* ---- render: a tendon crosses a joint at its moment arm, on the side its sign says */
static void test_render_paths_and_cli(void **u) {
  (void)u;
  fc_model m;
  load_builtin(&m, "human");
  double q[FC_NJ] = {0, 0, 0, 0};
  fc_netout o;
  fc_render_bare(&m, q, &o);
  int kp = fc_element_index(&m, "P"), ke = fc_element_index(&m, "E");
  double pts[24][3];
  int n = fc_render_path(&m, &o, kp, pts);
  int found = 0;
  for (int i = 0; i < n; i++)
    if (fabs(pts[i][0]) < 1e-9 && fabs(pts[i][1] - 12.0) < 1e-9) found = 1; /* FDP: 12 mm palmar at the MCP */
  assert_true(found);
  found = 0;
  n = fc_render_path(&m, &o, ke, pts);
  for (int i = 0; i < n; i++)
    if (fabs(pts[i][0]) < 1e-9 && fabs(pts[i][1] + 7.77) < 1e-9) found = 1; /* ED: 7.77 mm dorsal */
  assert_true(found);
  fc_model_free(&m);
  char d[128], args[500], p[300];
  fc_tmpdir(d, sizeof d, "render", "rnd");
  assert_int_equal(mkdir(d, 0755), 0);
  snprintf(args, sizeof args, "render --from flexed --contact pin FDP=weight:10 --out %s/a.png", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/a.png", d);
  assert_true(fc_file_has(p, "fingercap params checksum"));
  snprintf(args, sizeof args, "render --frames data/sequence_three_pulls.ini --out %s/frames", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/frames/frame_003.png", d);
  assert_true(fc_exists(p));
  /* every frame records the command that drew it, and the model */
  assert_true(fc_file_has(p, "render --frames data/sequence_three_pulls.ini"));
  assert_true(fc_file_has(p, "fnv1a64:"));
  snprintf(p, sizeof p, "%s/frames/.fingercap-output", d);
  assert_true(fc_file_has(p, "command: "));
  assert_true(fc_file_has(p, "render --frames"));
  snprintf(args, sizeof args, "render --posture 0,45,45,130 --out %s/b.png", d);
  assert_int_equal(run_cli(args), 2);
  snprintf(p, sizeof p, "%s/b.png", d);
  assert_false(fc_exists(p));
  fc_rmdir(d);
}

/* ---- figures read back as images: a colour bar lies beside the axes, outside the data, and the axes
   span the data (a heat map's cells reach the frame on both sides; not an axis 40 % longer than the
   data, as a colour bar kept inside the frame made it) */

typedef struct {
  int w, h;
  unsigned char *rgb;
} image;

static void read_png(const char *path, image *im) {
  png_image pi;
  memset(&pi, 0, sizeof pi);
  pi.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&pi, path)) fail_msg("%s: not a PNG", path);
  pi.format = PNG_FORMAT_RGB;
  im->w = (int)pi.width;
  im->h = (int)pi.height;
  im->rgb = malloc(PNG_IMAGE_SIZE(pi));
  assert_non_null(im->rgb);
  if (!png_image_finish_read(&pi, NULL, im->rgb, 0, NULL)) fail_msg("%s: cannot read", path);
}
static const unsigned char *px(const image *im, int x, int y) { return im->rgb + 3 * ((size_t)y * im->w + x); }
/* the axes' black, antialiased to a dark grey (not a dark colour of the scale) */
static int is_black(const unsigned char *c) { return c[0] < 110 && abs(c[0] - c[1]) < 12 && abs(c[1] - c[2]) < 12; }
static int is_white(const unsigned char *c) { return c[0] > 245 && c[1] > 245 && c[2] > 245; }
/* the colour scale's top (viridis' yellow, 253 231 37) */
static int is_top(const unsigned char *c) { return c[0] > 230 && c[1] > 210 && c[2] < 90; }

/* the data frame of the panel in rows y0..y1: its sides are the columns with the longest vertical runs of
   the axes' colour (the frame and its grid lines; a colour bar's outline is shorter), *xl and *xr the
   outermost, *yt and *yb the run's ends */
static void frame_of(const image *im, int y0, int y1, int *xl, int *xr, int *yt, int *yb) {
  int *run = calloc((size_t)im->w, sizeof *run), *top = calloc((size_t)im->w, sizeof *top), best = 0;
  for (int x = 0; x < im->w; x++)
    for (int y = y0; y < y1;) {
      if (!is_black(px(im, x, y))) {
        y++;
        continue;
      }
      int e = y;
      while (e < y1 && is_black(px(im, x, e))) e++;
      if (e - y > run[x]) run[x] = e - y, top[x] = y;
      y = e;
    }
  for (int x = 0; x < im->w; x++)
    if (run[x] > best) best = run[x];
  assert_true(best > (y1 - y0) / 3);
  *xl = -1;
  for (int x = 0; x < im->w; x++)
    if (run[x] >= 0.95 * best) {
      if (*xl < 0) *xl = x, *yt = top[x], *yb = top[x] + run[x] - 1;
      *xr = x;
    }
  free(run);
  free(top);
}

/* the rightmost column in rows y0..y1 holding the colour scale's top colour */
static int rightmost_top(const image *im, int y0, int y1) {
  int r = -1;
  for (int y = y0; y < y1; y++)
    for (int x = 0; x < im->w; x++)
      if (is_top(px(im, x, y)) && x > r) r = x;
  return r;
}

static void test_figures_colour_bar_outside(void **u) {
  (void)u;
  char d[128], args[600], p[300];
  fc_tmpdir(d, sizeof d, "render", "fig");
  snprintf(args, sizeof args, "map --step 10 --out %s/m", d);
  assert_int_equal(run_cli(args), 0);
  /* every heat map: the bar right of the frame, the cells from its left edge to its right edge */
  static const char *const maps[] = {"map_palmar_N.png", "map_distal_N.png", "map_volume_N3.png"};
  for (int i = 0; i < FC_N(maps); i++) {
    snprintf(p, sizeof p, "%s/m/%s", d, maps[i]);
    image im;
    read_png(p, &im);
    int xl, xr, yt, yb;
    frame_of(&im, 0, im.h, &xl, &xr, &yt, &yb);
    const int bar = rightmost_top(&im, 0, im.h);
    if (bar <= xr + 3)
      fail_msg("%s: the colour bar (its top at column %d) is not right of the frame (%d..%d)", maps[i], bar, xl, xr);
    /* the frame's middle row: coloured cells up to both edges */
    const int y = (yt + yb) / 2;
    int first = -1, last = -1;
    for (int x = xl + 2; x < xr - 1; x++)
      if (!is_white(px(&im, x, y)) && !is_black(px(&im, x, y))) {
        if (first < 0) first = x;
        last = x;
      }
    const int span = xr - xl;
    if (first < 0 || first > xl + span / 20 || last < xr - span / 20)
      fail_msg("%s: the data covers columns %d..%d of the frame's %d..%d (the axis spans more than the data)", maps[i],
               first, last, xl, xr);
    free(im.rgb);
  }
  /* a render in contact: its tension bar right of the side view's frame (the upper half) */
  snprintf(args, sizeof args, "render --from flexed --contact pin FDP=weight:20 --out %s/r.png", d);
  assert_int_equal(run_cli(args), 0);
  snprintf(p, sizeof p, "%s/r.png", d);
  image im;
  read_png(p, &im);
  int xl, xr, yt, yb;
  frame_of(&im, 0, im.h / 2, &xl, &xr, &yt, &yb);
  const int bar = rightmost_top(&im, 0, im.h / 2);
  if (bar <= xr + 3)
    fail_msg("render: the tension bar (column %d) is not right of the side view's frame (%d..%d)", bar, xl, xr);
  free(im.rgb);
  fc_rmdir(d);
}

int test_render_group(int *n) {
  const struct CMUnitTest t[] = {cmocka_unit_test(test_render_paths_and_cli),
                                 cmocka_unit_test(test_figures_colour_bar_outside)};
  *n = FC_N(t);
  return cmocka_run_group_tests_name("render", t, NULL, NULL);
}
