# The topic types, generated once by idlc into C (tdswitch.h / tdswitch.c in this folder's binary dir).
# idlc_generate makes an INTERFACE target whose generated .c is compiled into whoever links it, so
# exactly one library links it (PRIVATE): tdswitch_runtime. Everyone else gets the types through it.
idlc_generate(TARGET tdswitch_idl FILES tdswitch.idl WARNINGS no-implicit-extensibility)
