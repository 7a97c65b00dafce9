# Writes a C++ source that holds the text of INPUT as a string constant NAME in namespace NS,
# so a file such as the HTML report template ships inside the binary.
file(READ "${INPUT}" content)
string(FIND "${content}" ")embedded\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )embedded\"")
endif()
file(WRITE "${OUTPUT}" "// Generated from ${INPUT} by cmake/embed_text.cmake; do not edit.\n"
  "namespace ${NS} {\nextern const char* const ${NAME};\nconst char* const ${NAME} = R\"embedded(${content})embedded\";\n}\n")
