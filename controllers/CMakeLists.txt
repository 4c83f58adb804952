# The lower-level policy (LLP) agent. No DDS; it speaks the driver's messages, not the plant.
add_library(tdswitch_controllers llp_agent.cpp span_review.cpp)
tdswitch_folder_includes(tdswitch_controllers controllers PUBLIC)
target_link_libraries(tdswitch_controllers PUBLIC tdswitch_messages tdswitch_facl)
