# The topic contract. fastddsgen generates the C++ types at build time into
# the build tree (nothing generated is committed): hx_idl. The IDL texts are
# embedded too (hx_idl_text), for the generic decoder of `hx echo` and the
# recorder's MCAP schemas.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(HX_IDL_FILES common glove lookup scene cable diagnostics demo replay frames foxglove world)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen/hx)
file(MAKE_DIRECTORY ${gen_dir})

set(generated_sources)
set(idl_paths)
foreach(name ${HX_IDL_FILES})
  set(idl ${CMAKE_CURRENT_SOURCE_DIR}/hx/${name}.idl)
  list(APPEND idl_paths ${idl})
  set(outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx
              ${gen_dir}/${name}PubSubTypes.h ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl}
    DEPENDS ${idl} ${CMAKE_CURRENT_SOURCE_DIR}/hx/common.idl
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "fastddsgen hx/${name}.idl"
    VERBATIM)
  list(APPEND generated_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

add_library(hx_idl STATIC ${generated_sources})
target_include_directories(hx_idl SYSTEM PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/gen>
                                                $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(hx_idl PUBLIC fastrtps fastcdr)
set_target_properties(hx_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# Embedded IDL texts: hx::idl_files() in hx/idl_text.h.
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/idl_text_data.cc)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DOUT=${embedded} -DIDL_DIR=${CMAKE_CURRENT_SOURCE_DIR}/hx
          "-DNAMES=${HX_IDL_FILES}" -P ${PROJECT_SOURCE_DIR}/cmake/EmbedIdl.cmake
  DEPENDS ${idl_paths} ${PROJECT_SOURCE_DIR}/cmake/EmbedIdl.cmake
  COMMENT "Embedding IDL texts"
  VERBATIM)
hx_add_library(hx_idl_text SOURCES ${embedded} idl_text.cc cdr_decoder.cc cdr_columns.cc cdr_encoder.cc)

# The decoder checked against fastddsgen serialization of every hx type.
hx_add_test(cdr_decoder_test SOURCES test/cdr_decoder_test.cc DEPS hx_idl_text hx_idl)
hx_add_test(cdr_columns_test SOURCES test/cdr_columns_test.cc DEPS hx_idl_text hx_idl)
hx_add_test(cdr_encoder_test SOURCES test/cdr_encoder_test.cc DEPS hx_idl_text hx_idl)
