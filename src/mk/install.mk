# install.mk: make install and make uninstall.

# make install PREFIX=/usr/local DESTDIR=: the program, the shared library (with its soname links),
# fingercap.h, fingercap.pc, the man page (made by the program from its option tables), the documents
# it refers to (PREFIX/share/doc/fingercap), and the data the program finds at run time relative to
# PREFIX (PREFIX/share/fingercap: postures, the shipped parameter sets, the explorer's page with its
# three.js, fetched by make web-deps first when it is missing). make uninstall removes exactly those.
PREFIX ?= /usr/local
SHARE  := $(DESTDIR)$(PREFIX)/share/fingercap
THREE_FILES := build/three.module.js examples/jsm/controls/OrbitControls.js examples/jsm/geometries/ConvexGeometry.js \
               examples/jsm/math/ConvexHull.js LICENSE package.json
DOCS := README.md docs/model.md docs/population.md docs/glossary.md LICENSE
$(B)fingercap.1: $(B)fingercap
	$(B)fingercap --manual > $@.tmp && mv $@.tmp $@

install: $(B)fingercap $(B)src/libfingercap.so $(B)fingercap.1
	@[ -f web/node_modules/three/build/three.module.js ] || $(MAKE) --no-print-directory web-deps
	@for f in $(THREE_FILES); do [ -f web/node_modules/three/$$f ] || { echo "make install: web/node_modules/three/$$f is missing: run make web-deps (npm ci) first; nothing was installed"; exit 2; }; done
	install -d $(DESTDIR)$(PREFIX)/share/doc/fingercap
	install -m 644 $(DOCS) $(DESTDIR)$(PREFIX)/share/doc/fingercap/
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/lib/pkgconfig $(DESTDIR)$(PREFIX)/include $(DESTDIR)$(PREFIX)/share/man/man1 \
	  $(SHARE)/postures $(SHARE)/models $(SHARE)/web
	install -m 755 $(B)fingercap $(DESTDIR)$(PREFIX)/bin/fingercap
	if [ -f $(B)fingercap-mpi.so ]; then install -D -m 644 $(B)fingercap-mpi.so $(DESTDIR)$(PREFIX)/lib/fingercap/fingercap-mpi.so; fi
	install -m 644 $(B)src/libfingercap.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/
	ln -sf libfingercap.so.$(VERSION) $(DESTDIR)$(PREFIX)/lib/libfingercap.so.$(SOVER)
	ln -sf libfingercap.so.$(SOVER) $(DESTDIR)$(PREFIX)/lib/libfingercap.so
	install -m 644 src/fingercap.h $(DESTDIR)$(PREFIX)/include/fingercap.h
	sed -e 's|@PREFIX@|$(PREFIX)|' -e 's|@VERSION@|$(VERSION)|' src/fingercap.pc.in > $(DESTDIR)$(PREFIX)/lib/pkgconfig/fingercap.pc
	install -m 644 $(B)fingercap.1 $(DESTDIR)$(PREFIX)/share/man/man1/fingercap.1
	install -m 644 postures/*.ini $(SHARE)/postures/
	cp -R analysis/models/. $(SHARE)/models/
	install -m 644 web/index.html web/explore.js web/style.css web/THIRD_PARTY.md $(SHARE)/web/
	@for f in $(THREE_FILES); do install -D -m 644 web/node_modules/three/$$f $(SHARE)/web/node_modules/three/$$f || exit 1; done

uninstall:
	rm -f $(DESTDIR)$(PREFIX)/bin/fingercap $(DESTDIR)$(PREFIX)/lib/libfingercap.so $(DESTDIR)$(PREFIX)/lib/libfingercap.so.$(SOVER) \
	  $(DESTDIR)$(PREFIX)/lib/libfingercap.so.$(VERSION) $(DESTDIR)$(PREFIX)/include/fingercap.h \
	  $(DESTDIR)$(PREFIX)/lib/pkgconfig/fingercap.pc $(DESTDIR)$(PREFIX)/share/man/man1/fingercap.1
	rm -rf $(SHARE) $(DESTDIR)$(PREFIX)/share/doc/fingercap $(DESTDIR)$(PREFIX)/lib/fingercap
