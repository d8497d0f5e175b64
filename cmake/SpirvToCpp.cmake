# Turns one SPIR-V binary into a C++ source file holding its 32-bit words.
file(READ "${SPV}" hex HEX)
string(LENGTH "${hex}" hex_len)
math(EXPR words "${hex_len} / 8")
# SPIR-V is little-endian on every target we build for: reorder each word's bytes.
string(REGEX REPLACE "(..)(..)(..)(..)" "0x\\4\\3\\2\\1u," body "${hex}")
string(REGEX REPLACE "(([^,]*,){8})" "\\1\n  " body "${body}")
file(WRITE "${OUT}" "// Generated from ${NAME}.spv; do not edit.\n#include <cstddef>\n#include <cstdint>\nnamespace sensable::gpu::generated {\nextern const std::uint32_t spirv_${NAME}[] = {\n  ${body}\n};\nextern const std::size_t spirv_${NAME}_words = ${words};\n}\n")
