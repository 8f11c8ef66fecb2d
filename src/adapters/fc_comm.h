/* fc_comm.h: the message passing a distributed run needs, as a table of functions, so that the
 * analyses share their work over ranks without depending on MPI: src/adapters/fc_mpi.c fills it
 * from Open MPI in the command line; a library caller may fill it from any transport.
 *
 * Messages are arrays of doubles (MPI_DOUBLE on the wire, so ranks of different byte orders
 * agree). Only rank 0's calling thread uses it. */
#ifndef FC_COMM_H
#define FC_COMM_H

typedef struct fc_comm {
  int rank, size;
  /* n doubles to rank dest with a tag (>= 0) */
  void (*send)(int dest, int tag, const double *buf, int n);
  /* a message waiting from any rank (block: wait for one): 1 with its source, tag and length in
     doubles, or 0 when none is waiting */
  int (*probe)(int block, int *src, int *tag, int *n);
  /* the message probed from src with tag, n doubles */
  void (*recv)(int src, int tag, double *buf, int n);
  /* collective: 1 when every rank passes ok != 0 */
  int (*all_ok)(int ok);
  /* every rank stops (after an error on one): does not return */
  void (*abort)(int code);
} fc_comm;

#endif
