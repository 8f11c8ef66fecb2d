/* fc_png.h: writing an RGB image as PNG (libpng; the only file that includes png.h), with text
 * chunks that carry the run's provenance. Written to a temporary file and renamed. */
#ifndef FC_PNG_H
#define FC_PNG_H

#include <stddef.h>

/* rgb: h rows of w pixels, 3 bytes each. keys/values: n tEXt chunks. 0 or -1 with message. */
int fc_png_write(const char *path, const unsigned char *rgb, int w, int h, const char *const *keys,
                 const char *const *values, int n, char *err, size_t errsz);

#endif
