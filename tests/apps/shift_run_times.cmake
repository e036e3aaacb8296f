# A run directory of another session: tests/data/tiny_run with every time moved by
# 1000 s, so that no reading falls on a frame of the tiny replay.
file(MAKE_DIRECTORY ${TO})
file(COPY ${FROM}/landmarks.txt DESTINATION ${TO})
foreach(name associations.txt detections.txt)
  file(READ ${FROM}/${name} content)
  string(REPLACE "1305031102." "1305032102." content "${content}")
  file(WRITE ${TO}/${name} "${content}")
endforeach()
