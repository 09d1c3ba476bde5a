/* SPDX-License-Identifier: BSD-2-Clause */
/* mkmd.c -- writes the FMU's modelDescription.xml for a compiled model
 * (make fmu): mkmd [-3] MODEL.msk OUT.xml (-3: FMI 3.0, fmu/fmu3.c's value
 * references: the Float64s as FMI 2.0's Reals, the Booleans after them,
 * time last).  The variables come from fmu_vars(),
 * which the FMU itself reads, and the GUID from the model file's bytes,
 * which the FMU checks at fmi2Instantiate. */
#include "fmu_vars.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *causality(int k)
{
	int c = fmu_causality(k);
	return c == FC_PARAM ? "parameter" : c == FC_INPUT ? "input" : "output";
}

static void xml_text(FILE *fp, const char *s)
{
	for (; *s; s++) {
		if (*s == '&') fputs("&amp;", fp);
		else if (*s == '<') fputs("&lt;", fp);
		else if (*s == '>') fputs("&gt;", fp);
		else if (*s == '"') fputs("&quot;", fp);
		else putc(*s, fp);
	}
}

/* a Real (Float64) variable's unit, range and start: one writer for both
 * versions */
static void real_attrs(FILE *fp, const fmu_var *x)
{
	char num[64];
	if (x->unit) fprintf(fp, " unit=\"%s\"", x->unit);
	if (x->kind == FV_EXC || x->kind == FV_GEXC) fputs(" min=\"0\" max=\"1\"", fp);
	if (x->kind == FV_F0S) fputs(" min=\"1e-09\"", fp);
	if (x->kind == FV_STEP) fputs(" min=\"1e-06\" max=\"0.1\"", fp);
	if (x->kind == FV_FLOOR && x->idx > 0) fputs(" min=\"-1.5\" max=\"1.5\"", fp);
	if (fmu_causality(x->kind) != FC_OUTPUT) { msk_fmt_num(num, sizeof num, x->start); fprintf(fp, " start=\"%s\"", num); }
}

int main(int argc, char **argv)
{
	msk_model *m = NULL;
	msk_err err;
	fmu_var *v;
	char guid[39], tmp[4096];
	int n, i, k, no = 0, v3 = 0, nr = 0, nb = 0;
	FILE *fp;
	if (argc == 4 && !strcmp(argv[1], "-3")) { v3 = 1; argv++; argc--; }
	if (argc != 3) { fprintf(stderr, "usage: mkmd [-3] MODEL.msk OUT.xml\n"); return 2; }
	if (msk_model_load(argv[1], &m, &err)) {
		char buf[600];
		msk_err_format(&err, buf, sizeof buf);
		fprintf(stderr, "mkmd: %s\n", buf);
		return 1;
	}
	if (fmu_guid(argv[1], guid) || !(v = fmu_vars(m, &n))) { fprintf(stderr, "mkmd: %s: cannot read\n", argv[1]); return 1; }
	snprintf(tmp, sizeof tmp, "%s.tmp", argv[2]);
	if (!(fp = fopen(tmp, "w"))) { fprintf(stderr, "mkmd: %s: cannot write\n", tmp); return 1; }
	for (i = 0; i < n; i++) {
		if (v[i].type == FV_REAL) nr++;
		else nb++;
	}
	fprintf(fp, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
	        "<fmiModelDescription fmiVersion=\"%s\" modelName=\"msk_", v3 ? "3.0" : "2.0");
	xml_text(fp, m->name);
	if (v3)
		fprintf(fp, "\" instantiationToken=\"%s\"\n  description=\"msk: muscle-driven forward dynamics of the lower limb (ODE, Hill muscles, ligaments)\"\n"
		        "  generationTool=\"msk %s (fmu/mkmd.c)\" variableNamingConvention=\"flat\">\n"
		        "  <CoSimulation modelIdentifier=\"msk\" canHandleVariableCommunicationStepSize=\"true\"\n"
		        "    canBeInstantiatedOnlyOncePerProcess=\"false\" canGetAndSetFMUState=\"true\" canSerializeFMUState=\"true\"\n"
		        "    providesDirectionalDerivatives=\"false\" providesAdjointDerivatives=\"false\" hasEventMode=\"false\"\n"
		        "    canReturnEarlyAfterIntermediateUpdate=\"false\" providesIntermediateUpdate=\"false\" mightReturnEarlyFromDoStep=\"false\"/>\n",
		        guid, MSK_VERSION);
	else
		fprintf(fp, "\" guid=\"%s\"\n  description=\"msk: muscle-driven forward dynamics of the lower limb (ODE, Hill muscles, ligaments)\"\n"
		        "  generationTool=\"msk %s (fmu/mkmd.c)\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n"
		        "  <CoSimulation modelIdentifier=\"msk\" canHandleVariableCommunicationStepSize=\"true\"\n"
		        "    canInterpolateInputs=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\"\n"
		        "    canGetAndSetFMUstate=\"true\" canSerializeFMUstate=\"true\" providesDirectionalDerivative=\"false\"/>\n",
		        guid, MSK_VERSION);
	fprintf(fp, "  <UnitDefinitions>\n"
	        "    <Unit name=\"s\"><BaseUnit s=\"1\"/></Unit>\n"
	        "    <Unit name=\"m\"><BaseUnit m=\"1\"/></Unit>\n"
	        "    <Unit name=\"m/s\"><BaseUnit m=\"1\" s=\"-1\"/></Unit>\n"
	        "    <Unit name=\"rad\"><BaseUnit rad=\"1\"/><DisplayUnit name=\"deg\" factor=\"57.29577951308232\"/></Unit>\n"
	        "    <Unit name=\"rad/s\"><BaseUnit rad=\"1\" s=\"-1\"/><DisplayUnit name=\"deg/s\" factor=\"57.29577951308232\"/></Unit>\n"
	        "    <Unit name=\"N\"><BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/></Unit>\n"
	        "    <Unit name=\"N.m\"><BaseUnit kg=\"1\" m=\"2\" s=\"-2\"/></Unit>\n"
	        "  </UnitDefinitions>\n"
	        "  <LogCategories>\n"
	        "    <Category name=\"logStatusError\" description=\"errors: bad inputs, failed steps\"/>\n"
	        "    <Category name=\"logStatusWarning\" description=\"warnings\"/>\n"
	        "  </LogCategories>\n"
	        "  <DefaultExperiment startTime=\"0\" stopTime=\"1\" stepSize=\"%g\"/>\n"
	        "  <ModelVariables>\n", FMU_STEP_DEFAULT);
	if (v3)
		fprintf(fp, "    <Float64 name=\"time\" valueReference=\"%d\" causality=\"independent\" variability=\"continuous\" unit=\"s\" description=\"simulation time\"/>\n", nr + nb);
	for (i = 0; i < n && v3; i++) {
		const char *c = causality(v[i].kind);
		int par = fmu_causality(v[i].kind) == FC_PARAM;
		fprintf(fp, "    <%s name=\"", v[i].type == FV_BOOL ? "Boolean" : "Float64");
		xml_text(fp, v[i].name);
		fprintf(fp, "\" valueReference=\"%u\" causality=\"%s\" variability=\"%s\"", v[i].type == FV_BOOL ? v[i].vr + (unsigned)nr : v[i].vr, c,
		        par ? "fixed" : v[i].type == FV_BOOL ? "discrete" : "continuous");
		if (par) fputs(" initial=\"exact\"", fp);
		fputs(" description=\"", fp);
		xml_text(fp, v[i].desc);
		fputs("\"", fp);
		if (v[i].type == FV_BOOL) fprintf(fp, " start=\"%s\"", v[i].start != 0 ? "true" : "false");
		else {
			real_attrs(fp, &v[i]);
		}
		fputs("/>\n", fp);
	}
	for (i = 0; i < n && !v3; i++) {
		const char *c = causality(v[i].kind);
		int par = fmu_causality(v[i].kind) == FC_PARAM;
		fprintf(fp, "    <!-- %d --><ScalarVariable name=\"", i + 1);
		xml_text(fp, v[i].name);
		fprintf(fp, "\" valueReference=\"%u\" causality=\"%s\" variability=\"%s\"", v[i].vr, c,
		        par ? "fixed" : "continuous");
		if (par) fputs(" initial=\"exact\"", fp);
		fputs(" description=\"", fp);
		xml_text(fp, v[i].desc);
		fputs("\">", fp);
		if (v[i].type == FV_BOOL) fprintf(fp, "<Boolean start=\"%s\"/>", v[i].start != 0 ? "true" : "false");
		else {
			fputs("<Real", fp);
			real_attrs(fp, &v[i]);
			fputs("/>", fp);
		}
		fputs("</ScalarVariable>\n", fp);
	}
	if (v3) {
		fputs("  </ModelVariables>\n  <ModelStructure>\n", fp);
		for (k = 0; k < 2; k++)
			for (i = 0; i < n; i++)
				if (!strcmp(causality(v[i].kind), "output")) fprintf(fp, "    <%s valueReference=\"%u\"/>\n", k ? "InitialUnknown" : "Output", v[i].vr);
	} else fputs("  </ModelVariables>\n  <ModelStructure>\n    <Outputs>\n", fp);
	for (k = 0; k < 2 && !v3; k++) {
		for (i = 0; i < n; i++)
			if (!strcmp(causality(v[i].kind), "output")) { fprintf(fp, "      <Unknown index=\"%d\"/>\n", i + 1); no++; }
		fputs(k == 0 ? "    </Outputs>\n    <InitialUnknowns>\n" : "    </InitialUnknowns>\n", fp);
	}
	fputs("  </ModelStructure>\n</fmiModelDescription>\n", fp);
	if (fclose(fp) || rename(tmp, argv[2])) { fprintf(stderr, "mkmd: %s: write error\n", argv[2]); remove(tmp); return 1; }
	free(v);
	msk_model_free(m);
	return 0;
}
