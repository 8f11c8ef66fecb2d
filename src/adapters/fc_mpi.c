/* fc_mpi.c: fc_mpi.h. */
#include "fc_mpi.h"

#include <stdlib.h>

#ifdef FC_HAVE_MPI
#include <mpi.h>
#endif

int fc_mpi_launched(void) {
  /* Open MPI's mpirun, then PMIx and Slurm's launchers */
  static const char *vars[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_SIZE", "PMI_SIZE", "SLURM_NTASKS"};
  for (int i = 0; i < 4; i++) {
    const char *v = getenv(vars[i]);
    if (v && atoi(v) > 0) {
      /* SLURM_NTASKS is set in a whole batch job, not only in srun's tasks */
      if (i == 3 && !getenv("SLURM_STEP_ID")) continue;
      return atoi(v);
    }
  }
  return 1;
}

#ifdef FC_HAVE_MPI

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

int fc_mpi_built(void) { return 1; }

const fc_comm *fc_mpi_start(int *argc, char ***argv) {
  if (fc_mpi_launched() <= 1 && !getenv("OMPI_COMM_WORLD_SIZE")) return NULL;
  if (!started) {
    int provided;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    started = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &comm.rank);
    MPI_Comm_size(MPI_COMM_WORLD, &comm.size);
  }
  return &comm;
}

void fc_mpi_stop(void) {
  if (started) MPI_Finalize();
  started = 0;
}

#else

int fc_mpi_built(void) { return 0; }
const fc_comm *fc_mpi_start(int *argc, char ***argv) {
  (void)argc;
  (void)argv;
  return NULL;
}
void fc_mpi_stop(void) {}

#endif
