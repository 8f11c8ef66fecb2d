/* fc_png.c: the libpng adapter. */
#include "fc_png.h"

#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fc_io.h"

int fc_png_write(const char *path, const unsigned char *rgb, int w, int h, const char *const *keys,
                 const char *const *values, int n, char *err, size_t errsz) {
  fc_out o;
  if (fc_out_open(&o, path)) {
    snprintf(err, errsz, "%s: cannot write", path);
    return -1;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  png_textp text = calloc((size_t)(n > 0 ? n : 1), sizeof(png_text));
  if (!png || !info || !text) {
    fc_out_abort(&o);
    free(text);
    png_destroy_write_struct(&png, &info);
    snprintf(err, errsz, "%s: out of memory", path);
    return -1;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    free(text);
    fc_out_abort(&o);
    snprintf(err, errsz, "%s: libpng failed", path);
    return -1;
  }
  png_init_io(png, o.f);
  png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  for (int i = 0; i < n; i++) {
    text[i].compression = PNG_TEXT_COMPRESSION_NONE;
    text[i].key = (png_charp)keys[i];
    text[i].text = (png_charp)values[i];
  }
  if (n) png_set_text(png, info, text, n);
  png_write_info(png, info);
  for (int y = 0; y < h; y++) png_write_row(png, (png_const_bytep)(rgb + (size_t)y * (size_t)w * 3));
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  free(text);
  if (fc_out_commit(&o)) {
    snprintf(err, errsz, "%s: write failed", path);
    return -1;
  }
  return 0;
}
