/* fc_h5.h: tables as HDF5 files (Debian's libhdf5, opened with dlopen by its soname the first time
 * a table is written, so that no other command loads it).
 *
 * A table is one group of 1-D datasets, one a column, each with its unit as an attribute ("units"),
 * and the file's root carries the run's provenance as string attributes (the PNG text chunks'
 * keys: fingercap version, model, parameters' checksum, seed, command line) and a description.
 * h5py reads a column as f["samples"]["pip_deg"][:], MATLAB as h5read(file, "/samples/pip_deg"). */
#ifndef FC_H5_H
#define FC_H5_H

#include <stddef.h>

struct fc_prov;

typedef struct {
  const char *name, *units; /* the column's name (the CSV's header word) and unit */
  const double *v;          /* its values: v[i * stride], i < n */
  size_t stride;
  double scale; /* each value times this (1: as it is) */
  int as_uint8; /* stored as 8-bit unsigned integers (a flag column) */
} fc_h5_col;

/* the table written to path (through path.tmp, renamed when whole): group `group`, ncol columns
   of n rows, the provenance and the description as the root's attributes. 0, or -1 with the
   reason (libhdf5 missing, a write failed: nothing left at path). */
int fc_h5_write_table(const char *path, const char *group, const char *description, const struct fc_prov *pv, int ncol,
                      const fc_h5_col *cols, long n, char *err, size_t errsz);

/* can tables be written as HDF5 here (libhdf5 loads)? 1 or 0, and why not in err */
int fc_h5_available(char *err, size_t errsz);

#endif
