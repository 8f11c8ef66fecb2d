/* fc_h5.c: libhdf5 behind fc_h5.h, opened when the first table is written. */
#include "fc_h5.h"

#include "fc_dl.h"
#include "fc_io.h"
#include "fc_model.h" /* FC_VERSION */

#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h> /* the types (hid_t, hsize_t, herr_t); every call goes through the pointers below */

#ifndef FC_HDF5_SONAME
#define FC_HDF5_SONAME "libhdf5_serial.so.103"
#endif

/* the header's macros for these call H5open (linked): their values, as HDF5 1.10 defines them */
#define ACC_TRUNC 0x0002u

static struct {
  herr_t (*dont_atexit)(void);
  herr_t (*open)(void);
  herr_t (*eset_auto)(hid_t, H5E_auto2_t, void *);
  hid_t (*fcreate)(const char *, unsigned, hid_t, hid_t);
  herr_t (*fclose)(hid_t);
  hid_t (*gcreate)(hid_t, const char *, hid_t, hid_t, hid_t);
  herr_t (*gclose)(hid_t);
  hid_t (*screate_simple)(int, const hsize_t *, const hsize_t *);
  hid_t (*screate)(H5S_class_t);
  herr_t (*sclose)(hid_t);
  hid_t (*dcreate)(hid_t, const char *, hid_t, hid_t, hid_t, hid_t, hid_t);
  herr_t (*dwrite)(hid_t, hid_t, hid_t, hid_t, hid_t, const void *);
  herr_t (*dclose)(hid_t);
  hid_t (*acreate)(hid_t, const char *, hid_t, hid_t, hid_t, hid_t);
  herr_t (*awrite)(hid_t, hid_t, const void *);
  herr_t (*aclose)(hid_t);
  hid_t (*tcopy)(hid_t);
  herr_t (*tset_size)(hid_t, size_t);
  herr_t (*tclose)(hid_t);
  hid_t *native_double, *native_uchar, *c_s1, *std_i64le;
} h5;
static pthread_once_t h5_once = PTHREAD_ONCE_INIT;
static char h5_err[300];

static void h5_load(void) {
  const fc_dl_sym sym[] = {{(void **)&h5.dont_atexit, "H5dont_atexit"},
                           {(void **)&h5.open, "H5open"},
                           {(void **)&h5.eset_auto, "H5Eset_auto2"},
                           {(void **)&h5.fcreate, "H5Fcreate"},
                           {(void **)&h5.fclose, "H5Fclose"},
                           {(void **)&h5.gcreate, "H5Gcreate2"},
                           {(void **)&h5.gclose, "H5Gclose"},
                           {(void **)&h5.screate_simple, "H5Screate_simple"},
                           {(void **)&h5.screate, "H5Screate"},
                           {(void **)&h5.sclose, "H5Sclose"},
                           {(void **)&h5.dcreate, "H5Dcreate2"},
                           {(void **)&h5.dwrite, "H5Dwrite"},
                           {(void **)&h5.dclose, "H5Dclose"},
                           {(void **)&h5.acreate, "H5Acreate2"},
                           {(void **)&h5.awrite, "H5Awrite"},
                           {(void **)&h5.aclose, "H5Aclose"},
                           {(void **)&h5.tcopy, "H5Tcopy"},
                           {(void **)&h5.tset_size, "H5Tset_size"},
                           {(void **)&h5.tclose, "H5Tclose"},
                           {(void **)&h5.native_double, "H5T_NATIVE_DOUBLE_g"},
                           {(void **)&h5.native_uchar, "H5T_NATIVE_UCHAR_g"},
                           {(void **)&h5.c_s1, "H5T_C_S1_g"},
                           {(void **)&h5.std_i64le, "H5T_STD_I64LE_g"}};
  if (fc_dl_open(FC_HDF5_SONAME, "libhdf5_serial.so", 0, "libhdf5", "libhdf5-103-1", sym,
                 (int)(sizeof sym / sizeof *sym), h5_err, sizeof h5_err))
    return;
  /* no exit handler: after a failed write (a full disk) the file stays open inside the library,
     and its handler's close of it at exit crashes; every file is closed here, and the process's
     exit frees the rest */
  h5.dont_atexit();
  if (h5.open() < 0) { /* the library's start: its type globals set */
    snprintf(h5_err, sizeof h5_err, "libhdf5 did not start (H5open)");
    h5.open = NULL;
    return;
  }
  h5.eset_auto(H5E_DEFAULT, NULL, NULL); /* its errors are returned, not printed */
}

int fc_h5_available(char *err, size_t errsz) {
  pthread_once(&h5_once, h5_load);
  if (!h5.open) snprintf(err, errsz, "%s", h5_err);
  return h5.open != NULL;
}

/* a string attribute on obj: 0 or -1 */
static int attr_str(hid_t obj, const char *name, const char *value) {
  hid_t t = h5.tcopy(*h5.c_s1), sp = h5.screate(H5S_SCALAR), a = -1;
  int bad = t < 0 || sp < 0 || h5.tset_size(t, strlen(value) + 1) < 0;
  if (!bad) bad = (a = h5.acreate(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT)) < 0 || h5.awrite(a, t, value) < 0;
  if (a >= 0) bad |= h5.aclose(a) < 0;
  if (sp >= 0) h5.sclose(sp);
  if (t >= 0) h5.tclose(t);
  return bad ? -1 : 0;
}

/* an integer attribute on obj: 0 or -1 */
static int attr_long(hid_t obj, const char *name, long value) {
  const int64_t v = value;
  hid_t sp = h5.screate(H5S_SCALAR), a = -1;
  int bad = sp < 0 || (a = h5.acreate(obj, name, *h5.std_i64le, sp, H5P_DEFAULT, H5P_DEFAULT)) < 0 ||
            h5.awrite(a, *h5.std_i64le, &v) < 0;
  if (a >= 0) bad |= h5.aclose(a) < 0;
  if (sp >= 0) h5.sclose(sp);
  return bad ? -1 : 0;
}

int fc_h5_write_table(const char *path, const char *group, const char *description, const fc_prov *pv, int ncol,
                      const fc_h5_col *cols, long n, char *err, size_t errsz) {
  if (!fc_h5_available(err, errsz)) return -1;
  char tmp[1200];
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  double *buf = malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  if (!buf) {
    snprintf(err, errsz, "out of memory for a table of %ld rows", n);
    return -1;
  }
  const char *what = "create";
  hid_t f = h5.fcreate(tmp, ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), g = -1;
  int bad = f < 0;
  if (!bad) {
    what = "write the provenance of";
    char sum[40];
    snprintf(sum, sizeof sum, "fnv1a64:%016llx", (unsigned long long)(pv ? pv->checksum : 0));
    bad = attr_str(f, "fingercap", FC_VERSION) || attr_str(f, "model", pv ? pv->model : "") ||
          attr_str(f, "params_checksum", sum) || attr_long(f, "seed", pv ? pv->seed : 0) ||
          attr_str(f, "command", pv ? pv->command : "") || attr_str(f, "description", description);
  }
  if (!bad) {
    what = "write the group of";
    bad = (g = h5.gcreate(f, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0;
  }
  const hsize_t dims[1] = {(hsize_t)n};
  for (int c = 0; c < ncol && !bad; c++) {
    const fc_h5_col *col = &cols[c];
    what = "write a column of";
    unsigned char *u8 = (unsigned char *)buf; /* a flag column in the same buffer */
    for (long i = 0; i < n; i++) {
      const double v = col->v[(size_t)i * col->stride] * col->scale;
      if (col->as_uint8) u8[i] = v != 0;
      else buf[i] = v;
    }
    const hid_t type = col->as_uint8 ? *h5.native_uchar : *h5.native_double;
    hid_t sp = h5.screate_simple(1, dims, NULL), d = -1;
    bad = sp < 0 || (d = h5.dcreate(g, col->name, type, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)) < 0 ||
          h5.dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0 || attr_str(d, "units", col->units);
    if (d >= 0) bad |= h5.dclose(d) < 0;
    if (sp >= 0) h5.sclose(sp);
  }
  if (g >= 0) bad |= h5.gclose(g) < 0;
  if (f >= 0) bad |= h5.fclose(f) < 0; /* the data reach the file here */
  free(buf);
  if (!bad && rename(tmp, path) != 0) {
    what = "rename into place";
    bad = 1;
  }
  if (bad) {
    unlink(tmp);
    snprintf(err, errsz, "%s: cannot %s the HDF5 table (a full disk, or no permission)", path, what);
    return -1;
  }
  return 0;
}
