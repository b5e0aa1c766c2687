# One folder per layer, added in dependency order: each layer uses only those before it. The
# layers, what each owns and what each may include: src/README.md (checked by
# tests/architecture/layer_test.cpp).
foreach(layer core api terrain robot sim sensors perception control hosting batch analysis study
              runner distributed report app)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
