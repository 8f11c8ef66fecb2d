/* fc_mpi_module.c: Open MPI behind fc_comm.h, built as a module of its own (fingercap-mpi.so,
 * linked with libmpi) that fc_mpi.c opens only in a process an MPI launcher started: a plain
 * `fingercap ...` never loads Open MPI's libraries. */
#include <mpi.h>
#include <stdlib.h>

#include "fc_comm.h"

const fc_comm *fc_mpi_module_start(int *argc, char ***argv);
void fc_mpi_module_stop(void);

static int started;

static void c_send(int dest, int tag, const double *buf, int n) {
  MPI_Send(buf, n, MPI_DOUBLE, dest, tag, MPI_COMM_WORLD);
}

static int c_probe(int block, int *src, int *tag, int *n) {
  MPI_Status st;
  int flag = 1;
  if (block) MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  else MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return 0;
  *src = st.MPI_SOURCE;
  *tag = st.MPI_TAG;
  MPI_Get_count(&st, MPI_DOUBLE, n);
  return 1;
}

static void c_recv(int src, int tag, double *buf, int n) {
  MPI_Recv(buf, n, MPI_DOUBLE, src, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
}

static int c_all_ok(int ok) {
  int in = ok != 0, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD);
  return out;
}

static void c_abort(int code) {
  MPI_Abort(MPI_COMM_WORLD, code);
  exit(code);
}

static fc_comm comm = {0, 1, c_send, c_probe, c_recv, c_all_ok, c_abort};

const fc_comm *fc_mpi_module_start(int *argc, char ***argv) {
  if (!started) {
    int provided;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    started = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &comm.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &comm.size);
  }
  return &comm;
}

void fc_mpi_module_stop(void) {
  if (started) MPI_Finalize();
  started = 0;
}
