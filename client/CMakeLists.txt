# The thin clients. They link the generated API and small libraries only, never the renderer.
# hvcast::client_connection: the server address, API token and TLS flags every client shares.
add_library(hvcast_client_connection STATIC connection.cpp)
add_library(hvcast::client_connection ALIAS hvcast_client_connection)
target_include_directories(hvcast_client_connection PUBLIC "${PROJECT_SOURCE_DIR}")
target_link_libraries(hvcast_client_connection PUBLIC hvcast::proto hvcast::base)
hvcast_warnings(hvcast_client_connection)

# hvcast::client_upload: uploads by digest with resume, and MakeScene (client/uploader.h).
add_library(hvcast_client_upload STATIC uploader.cpp)
add_library(hvcast::client_upload ALIAS hvcast_client_upload)
target_link_libraries(hvcast_client_upload PUBLIC hvcast::client_connection)
hvcast_warnings(hvcast_client_upload)

# hvcast-client: the command-line client (and the Ogg writer, for saved audio).
add_executable(hvcast-client main.cpp)
target_link_libraries(hvcast-client PRIVATE hvcast::client_connection hvcast::client_upload
  hvcast::oggopus Threads::Threads)
hvcast_warnings(hvcast-client)

# hvcast-web: the browser client's gateway and page.
add_subdirectory(web)

# The Python package (client/python): its modules and the ones protoc and grpc_python_plugin
# generate from proto/, copied into BUILD/python, where the tests import it from.
add_subdirectory(python)
