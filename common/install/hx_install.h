/* hx_install: what this build is and where its files are, from the running executable.
 *
 * The version and the commit are baked in at build time (meson's vcs_tag; "unknown" outside a
 * git checkout). Files are found relative to the executable, never by a path of the build
 * machine: installed, the executable sits in PREFIX/BINDIR or PREFIX/LIBEXECDIR/hexsim and the
 * data in PREFIX/DATADIR/hexsim; in the build tree, the services sit in BUILD/services and the
 * data the build copies in BUILD (BUILD/config). So an installed tree works with the source
 * tree gone, and a moved prefix still works.
 */
#ifndef HX_INSTALL_H
#define HX_INSTALL_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* the project version ("0.1.0") */
const char *hx_version(void);
/* the git commit the build was made from (40 hex digits, "-dirty" appended for local
 * changes), or "unknown" */
const char *hx_commit(void);

/* the directory of the running executable; 0, or -1 */
int hx_install_exe_dir(char *dir, size_t len);
/* a service executable by file name ("hexsim-clock"): PREFIX/LIBEXECDIR/hexsim/NAME from an
 * installed executable, else beside this one or in its services/ folder; 0 with its path, or -1 */
int hx_install_find_exe(const char *name, char *path, size_t len);
/* a data file by relative name ("config/cyclonedds-loopback.xml"): PREFIX/DATADIR/hexsim/NAME
 * from an installed executable, else in the build tree; 0 with its path, or -1 */
int hx_install_find_data(const char *name, char *path, size_t len);

#ifdef __cplusplus
}
#endif

#endif
