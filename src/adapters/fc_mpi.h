/* fc_mpi.h: Open MPI behind fc_comm.h, for the command line.
 *
 * fc_mpi_start initialises MPI only when the process was started by an MPI launcher (mpirun,
 * srun: the launcher's environment says so), so that a plain `fingercap ...` never pays for MPI
 * nor needs its daemons. Built without MPI (make MPI=0, or no Open MPI found), it returns NULL and
 * fc_mpi_launched says whether a launcher started several copies, which the caller refuses. */
#ifndef FC_MPI_H
#define FC_MPI_H

#include "fc_comm.h"

/* 1 when built with MPI */
int fc_mpi_built(void);
/* the number of processes a launcher says it started (1 when none) */
int fc_mpi_launched(void);
/* MPI initialised (threads funnelled through the main one) and its communicator, or NULL when
   not started by a launcher, or built without MPI */
const fc_comm *fc_mpi_start(int *argc, char ***argv);
/* MPI finalised, when started */
void fc_mpi_stop(void);

#endif
