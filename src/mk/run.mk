# run.mk: the main job (make run), the validation report (make validate) and the shipped
# calibrated sets (make calibrate).

# the main job on the built-in default model: the example analyses of analysis/ (force polytopes,
# reachable set, coupling envelope) into outputs/NAME/, and the core checks into outputs/core/:
# every shipped posture solved locked and pinned, the example protocol simulated with both
# integrators, the example sequences with and without friction, and the parameter set itself
OUT := outputs/core
LOADS_LOCKED := ED=weight:10 DI=weight:5 PI=weight:5 FDP=free FDS=free LUM=free
LOADS_PIN := FDP=weight:20 ED=free FDS=free LUM=free DI=free PI=free
run:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap
	@# outputs/ from a fingercap that did not mark its folders (.fingercap-output): regenerated whole
	@if [ -d outputs ] && ! find outputs -name .fingercap-output | grep -q . && find outputs -mindepth 1 -type d | grep -q .; then \
	  echo "outputs/: folders of an older fingercap (unmarked), removed"; find outputs -mindepth 1 -maxdepth 1 -type d -exec rm -rf {} +; fi
	@mkdir -p $(OUT)
	./fingercap params --out $(OUT)/params_human.ini
	@for p in postures/*.ini; do n=$$(basename $$p .ini); \
	  echo "solve $$n"; \
	  ./fingercap solve --lock $$p $(LOADS_LOCKED) --json --out $(OUT)/locked_$$n.json || exit 1; \
	  ./fingercap solve --from $$p --contact pin $(LOADS_PIN) --out $(OUT)/pin_fdp20_$$n.txt || exit 1; \
	  ./fingercap solve --from $$p --contact weld $(LOADS_PIN) --json --out $(OUT)/weld_fdp20_$$n.json || exit 1; \
	done
	./fingercap simulate --integrator bdf --out $(OUT)/flex_extend_bdf.csv analysis/flex_extend.ini
	./fingercap simulate --integrator rk4 --sample 0.002 --out $(OUT)/flex_extend_rk4.csv analysis/flex_extend.ini
	@for s in analysis/multi_*.ini; do n=$$(basename $$s .ini); \
	  echo "sequence $$n"; \
	  ./fingercap sequence --out $(OUT)/$${n}_nofriction.csv $$s || exit 1; \
	  ./fingercap sequence --model act --friction --out $(OUT)/$${n}_friction.csv $$s || exit 1; \
	done
	./fingercap validate --force --out outputs/moment_arm_study analysis/validate_*.ini
	@for a in analysis/forces_*.ini analysis/reach_*.ini analysis/coupling_*.ini analysis/map_*.ini analysis/fit_*.ini; do \
	  echo "analysis $$a"; ./fingercap run $$a --force > /dev/null || exit 1; \
	done
	@for d in analysis/design_*.ini; do echo "design $$d"; ./fingercap design $$d --force > /dev/null || exit 1; done
	@for p in analysis/population_*.ini; do echo "population $$p"; ./fingercap population $$p --force > /dev/null || exit 1; done
	./fingercap render --from flexed --contact pin FDP=weight:20 DI=weight:10 --out $(OUT)/render_flexed_pin.png
	./fingercap render --frames analysis/multi_ED_FDS_PI.ini --out outputs/frames_multi_ED_FDS_PI --force > /dev/null
	@echo "results in outputs/ (outputs/README.md lists them); open first:"
	@echo "  outputs/forces_flexed/report.md   the fingertip force sets at the flexed posture, with their spread over the sets"
	@echo "  outputs/coupling_population/report.md   the PIP:DIP coupling envelope of 200 perturbed fingers"
	@echo "  outputs/design/key_pinch_paralysed_intrinsics/report.md   an exoskeleton design with its uncertainty"

# the validation experiments of docs/model.md section 8 (analysis/validate_*.ini), with the human and
# brook sets, into outputs/moment_arm_study/report.md
validate:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap
	./fingercap validate --force --out outputs/moment_arm_study analysis/validate_*.ini

# the shipped calibrated sets: each fit file of analysis/calibration/ (with its data in
# analysis/calibration/data/) fitted into outputs/fit/NAME/, and its parameter file, report,
# tables and figures copied to analysis/models/NAME/, where --model NAME finds them
calibrate:
	@$(MAKE) --no-print-directory deps
	@$(MAKE) --no-print-directory fingercap
	@for f in analysis/calibration/*.ini; do n=$$(basename $$f .ini); \
	  echo "fit $$n"; ./fingercap fit $$f --force --threads 2 --out outputs/fit/$$n > /dev/null || exit 1; \
	  mkdir -p analysis/models/$$n/posterior && cp outputs/fit/$$n/*.ini outputs/fit/$$n/*.md outputs/fit/$$n/*.csv outputs/fit/$$n/*.png analysis/models/$$n/ && \
	  rm -f analysis/models/$$n/posterior/*.ini && cp outputs/fit/$$n/posterior/*.ini analysis/models/$$n/posterior/ || exit 1; \
	done
	@# the model classes compared on the same data (analysis/calibration/classes/SET-*.ini against SET-fit):
	@# each fitted, then ranked by cross-validated error into analysis/models/SET-fit/classes.md
	@for f in analysis/calibration/classes/*.ini; do n=$$(basename $$f .ini); \
	  echo "fit class $$n"; ./fingercap fit $$f --force --threads 2 --out outputs/fit/classes/$$n > /dev/null || exit 1; done
	@for s in human act; do \
	  { echo "# Model classes for \`$$s-fit\`, ranked by cross-validated error"; echo; \
	    echo "Each class is fitted by \`make calibrate\` to the same data with the same priors and settings; only what is free differs"; \
	    echo "(\`analysis/calibration/$$s-fit.ini\`, \`analysis/calibration/classes/$$s-*.ini\`). RMS of the scaled residuals (data in units of"; \
	    echo "their SD): training (fitted to every row) and cross-validated (each condition predicted by the fit made without it). A"; \
	    echo "class that lowers training error but not the cross-validated one fits noise, not the finger; with fewer values than free"; \
	    echo "parameters every class leaves most parameters to their priors (each report lists them)."; echo; \
	    echo "| class | free parameters | training RMS | cross-validated RMS | report |"; echo "|---|---|---|---|---|"; \
	    for r in outputs/fit/$$s-fit/report.md $$(for c in analysis/calibration/classes/$$s-*.ini; do echo outputs/fit/classes/$$(basename $$c .ini)/report.md; done); do \
	      awk -v r="$$r" '/^S: /{ match($$0, /training [0-9.]+/); tr = substr($$0, RSTART + 9, RLENGTH - 9); \
	        match($$0, /cross-validated [0-9.]+/); cv = substr($$0, RSTART + 16, RLENGTH - 16); \
	        match($$0, /with [0-9]+ free/); np = substr($$0, RSTART + 5, RLENGTH - 10); \
	        n = r; sub(/\/report.md$$/, "", n); sub(/.*\//, "", n); printf "%s|%s|%s|%s|%s\n", cv, n, np, tr, r }' "$$r"; \
	    done | sort -t'|' -k1,1g | awk -F'|' '{ printf "| `%s` | %s | %s | %s | `%s` |\n", $$2, $$3, $$4, $$1, $$5 }'; \
	  } > analysis/models/$$s-fit/classes.md; \
	  { echo; echo "## Model classes compared"; echo; tail -n +3 analysis/models/$$s-fit/classes.md; } >> analysis/models/$$s-fit/report.md; \
	  echo "ranked classes in analysis/models/$$s-fit/classes.md (and at the end of its report.md)"; done
