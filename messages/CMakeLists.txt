# The driver's messages (StepStatus, EpisodeStart, StepMessage, SwitchDecision, SwitchInput, the
# environment and the TD summary): header-only, no DDS. Floor 2, beside plant/, controllers/ and
# switch/, so that those speak one vocabulary without linking each other.
add_library(tdswitch_messages INTERFACE)
tdswitch_folder_includes(tdswitch_messages messages INTERFACE)
target_link_libraries(tdswitch_messages INTERFACE tdswitch_facl)
