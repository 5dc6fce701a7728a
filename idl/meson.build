# IDL types, compiled by idlc into the build directory.
