/* svc_mem: hand the C library's free heap memory back to the system as a run goes on.
 *
 * Cyclone DDS allocates and frees samples, receive buffers and history entries on its own
 * threads, each in its own glibc arena. glibc returns free memory to the system only from the
 * top of an arena, so a free hole in the middle stays resident once touched, and transient
 * allocations wander over the holes: resident memory creeps up to an arena's high-water mark
 * although the memory in use stays flat (docs/decisions.md, "Resident memory over long runs").
 * malloc_trim(0) releases the free pages of every arena (madvise), whatever their position.
 */
#include "svc_mem.h"

#include <malloc.h>

void svc_mem_trim(int64_t step, int64_t *trimmed)
{
  if (step - *trimmed < SVC_TRIM_STEPS)
    return;
  *trimmed = step;
  malloc_trim(0);
}
