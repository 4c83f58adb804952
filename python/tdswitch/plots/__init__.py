"""The plots of tdswitch runs (the tdswitch-plot* commands call these modules' main()):
run (one run, Fig. 4/6), fig7 (the territory's Fig. 7), report (`tdswitch reproduce`'s figures),
segments (runs side by side); common holds what they share. Needs matplotlib, not the C++ core."""
