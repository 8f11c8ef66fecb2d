/* fc_paths.h: where fingercap's data are at run time (the named postures, the shipped parameter
 * files, the explorer's page), found from where the running program or library is, never from
 * where it was built:
 *   $FINGERCAP_DATA/WHAT when set;
 *   beside the program in a source tree (./fingercap, tests/run_tests, build/sanitize/fingercap:
 *   the folder up to three levels above that holds postures/ and analysis/models/);
 *   PREFIX/share/fingercap/WHAT for a program in PREFIX/bin or a library in PREFIX/lib.
 * WHAT is "postures", "models" or "web". */
#ifndef FC_PATHS_H
#define FC_PATHS_H

/* the folder (a static string, the same for the whole run) */
const char *fc_paths_data_dir(const char *what);

#endif
