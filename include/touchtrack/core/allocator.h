// The process's memory allocator, set for a tracker that runs for hours.
#pragma once

namespace touchtrack {

// Blocks of 1 MiB and more (a frame's point cloud while detecting) are mapped on their own
// and go back to the system when freed. glibc otherwise raises that threshold to the largest
// block freed so far, after which such blocks come from the heap, and the resident size
// creeps up with its fragments at the first rare large search after the warm-up. The soak's
// 10,000 frames: peak 80.8 -> 76.5 MiB, +2.1 % -> +0.2 % after the warm-up (and +7.7 % ->
// +1.9 % with a tracker whose first global search came later). The heap keeps up to 64 MiB
// of free memory at its top instead of 128 KiB (fixing the first threshold fixes this one at
// its default): each frame's images and clouds went back to the system and were faulted in
// again, 350 page faults a frame. A streamed touch-study scene of 542 frames: 4.6 -> 2.95 s,
// system time 1.1 -> 0.1 s, the same peak resident size; the soak after its warm-up +0.4 ->
// +1.2 % (peak 77.1 -> 78.1 MiB).
// Call once, first thing in main.
void KeepResidentSizeSteady();

}  // namespace touchtrack
