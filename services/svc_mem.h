/* svc_mem: hand the C library's free heap memory back to the system as a run goes on. */
#ifndef SVC_MEM_H
#define SVC_MEM_H

#include <stdint.h>

#define SVC_TRIM_STEPS 10000   /* steps between two releases of free heap memory (svc_mem_trim) */

/* at step `step`, release the heap's free pages to the system if SVC_TRIM_STEPS have passed since
 * *trimmed (the step of the last release, updated; start it at 0) */
void svc_mem_trim(int64_t step, int64_t *trimmed);

#endif
