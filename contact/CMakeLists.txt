# rubble_contact -> core: contact detection, history and force models (the contact issue fills it).
add_library(rubble_contact INTERFACE)
target_link_libraries(rubble_contact INTERFACE rubble_core)
