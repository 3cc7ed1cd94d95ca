// Fuzzes ActionMap::Read (interpret/action_map.h) on actions.json, then asks it for the
// actions of a few gestures.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.h"
#include "touchtrack/interpret/action_map.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const touchtrack::fuzz::ScratchFolder scratch("action_map");
  const std::filesystem::path file = scratch.path() / "actions.json";
  touchtrack::fuzz::WriteBytes(file, touchtrack::fuzz::AsText(data, size));
  touchtrack::fuzz::ExpectCleanOutcome([&] {
    const touchtrack::ActionMap map = touchtrack::ActionMap::Read(file);
    touchtrack::GestureEvent event;
    for (const touchtrack::ActionRule& rule : map.rules()) {
      event.type = rule.gesture;
      event.direction = rule.direction.value_or(1);
      (void)map.ActionsFor(event, rule.object.value_or("mug"), rule.zone.value_or("zone 1"));
    }
  });
  return 0;
}
